// The lowest layer of sim/ reaching into the scenario: the layer check refuses it too.
#include "sim/scenario/scenario.hpp"
