// /design: where each row of a result file sits in its design (docs/result-file.md "/design"), so
// that a reader pairs Saltelli's A, B and A_B^i rows or follows a Morris trajectory without
// knowing the row order of include/tribomc/uq/design.hpp.
//   saltelli: block (enum A, B, A_B^<input>), base (int64), replicate (int32), input (int32:
//             the input whose column comes from B, −1 in A and B)
//   morris:   trajectory (int64), step (int32, 0 = start), input (int32, −1 at step 0),
//             delta (float64, the signed change of that input's level in unit-cube units)
//   other designs: no /design group (row i is draw i; replicate-major for lhs and sobol).
#pragma once

#include <hdf5.h>

namespace tribomc::uq {
class Design;
}

namespace tribomc::ensemble {

/// Write /design for a saltelli or morris design (no-op for the other kinds). Serial, rank 0, in
/// blocks of rows (memory flat in N).
void write_design_h5(hid_t file, const uq::Design& design);

}  // namespace tribomc::ensemble
