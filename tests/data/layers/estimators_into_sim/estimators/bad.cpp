// A software-under-test file that reaches into the engine: the layer check refuses it.
#include "sim/engine/run.hpp"
