// An engine file that reaches up into the studies: the layer check refuses it.
#include "sim/studies/paper.hpp"
