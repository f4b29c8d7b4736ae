// A truth-side file that reaches into the software under test: the layer check refuses it.
#include "models/measurement_record.hpp"
#include "estimators/gps_attitude.hpp"
