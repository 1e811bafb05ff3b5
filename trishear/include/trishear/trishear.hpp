#pragma once
// Umbrella header of the trishear module: parameters, the Zehnder & Allmendinger (2000)
// velocity field, forward/backward kinematics and flat marker beds.
#include "trishear/field.hpp"
#include "trishear/kinematics.hpp"
#include "trishear/params.hpp"
