// The record including a project header: the layer check refuses it.
#pragma once
#include <Eigen/Dense>
#include "models/frames.hpp"
