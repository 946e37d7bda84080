#pragma once
// Serial N_Vectors whose operations are compiled with the project's flags.
//
// Debian 12's SUNDIALS 6.4.1 (libsundials-*, 6.4.1+dfsg1-3) is built without optimization: its
// N_VDotProd_Serial keeps the loop index and the running sum on the stack (frame-pointer code,
// one store and reload per element), about 4 ns per element for a dot product and 8 ns for a
// weighted RMS norm on the 2.1 GHz development machine (tools: `gdb -batch -ex "disassemble
// N_VDotProd_Serial" /usr/lib/x86_64-linux-gnu/libsundials_nvecserial.so`, and a loop timing it).
// CVODE's per-step work is mostly such vector operations, so they dominated the transient's cost
// per step (docs/benchmarks.md). newFastSerial returns an ordinary serial vector (N_VNew_Serial:
// same content, same N_VGetArrayPointer) with the arithmetic, reduction and fused operations
// replaced by the loops of continuum/fast_nvector.cpp; clones inherit them (N_VCloneEmpty copies
// the operation table). Results are those of the serial vector up to the summation order (dot
// products and norms use four partial sums).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

namespace rheoband::continuum::detail {

N_Vector newFastSerial(sunindextype length, SUNContext ctx);
void useFastOperations(N_Vector serialVector);  // in place, on an N_VNew_Serial vector

}  // namespace rheoband::continuum::detail
