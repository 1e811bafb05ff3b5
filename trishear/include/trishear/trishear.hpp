#pragma once
// Umbrella header of the trishear module: parameters, the Zehnder & Allmendinger (2000)
// velocity field, forward/backward kinematics, flat marker beds and forward-modelled bed
// interfaces.
#include "trishear/beds.hpp"
#include "trishear/field.hpp"
#include "trishear/kinematics.hpp"
#include "trishear/params.hpp"
