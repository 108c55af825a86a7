// Implementation of algorithms.hpp (templates). Filled in by the model work (issue 2).
#pragma once
