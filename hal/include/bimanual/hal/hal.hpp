// Umbrella header for the HAL.
#pragma once

#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/clock.hpp"
#include "bimanual/hal/haptic.hpp"
#include "bimanual/hal/lifecycle.hpp"
#include "bimanual/hal/status.hpp"
