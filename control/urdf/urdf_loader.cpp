// Implemented by the model work (issue 2).
#include "bimanual/urdf/urdf_loader.hpp"
