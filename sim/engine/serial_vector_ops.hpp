// SUNDIALS' serial vector with the operations the integrators call most compiled with the
// project.
//
// Debian 12's libsundials (6.4.1+dfsg1-3) is built without optimisation: its N_V*_Serial keep
// every variable on the stack, and on the loop's two-element state the vector operations were
// a tenth of the full chain with ERK. The functions here do nvector_serial.c's arithmetic case
// for case (a linear sum's special cases are not all the same bits as the general a x + b y:
// a = b gives a (x + y)), and the linear combination that of sundials_nvector.c's fallback
// when a vector has no fused operation (a scale, then one linear sum per term), so the results
// are the same bits; tests/sim/test_serial_vector_ops.cpp compares each with SUNDIALS' own.
#pragma once

#include <sundials/sundials_nvector.h>

namespace gpsatt {

// Puts them in the operation table of v, a serial vector (N_VNew_Serial); the integrators'
// clones of v copy the table.
void use_project_serial_ops(N_Vector v);

}  // namespace gpsatt
