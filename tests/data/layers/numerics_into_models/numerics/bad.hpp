// A numerics/ header that reaches into the truth: the layer check refuses it.
#include <cmath>
#include "models/frames.hpp"
