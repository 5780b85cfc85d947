#pragma once
// The most modes of a panel, stated once: the input layer (Number of modes,
// Spanwise modes), taifun-admittance's options and the admittance file reader all refuse more.
//
// Why these values: the validated cases use at most 12 streamwise modes (the default of Number
// of modes) and a few spanwise ones; 64 x 16 = 1024 modes is already far beyond that. The cost
// grows with the mode count N = nx ny: the integrator's dense N x N matrices and the admittance
// table's N^2 complex entries per step row (1024^2 x 16 B = 16 MiB per row, times thousands of rows
// up to s_max) make more modes a memory failure rather than a computation, and the kernels' angle
// quadrature (AccuracyOptions::max_points) is sized for wavenumbers up to about 64 pi. These are
// the limits the input layer has always enforced (docs/input.md); taifun-admittance allowed 1024 x
// 256 and the reader 4096 x 4096, tables no run could use.
namespace taifun::modes {

inline constexpr int kMaxStreamwiseModes = 64;  // Number of modes, --modes NX
inline constexpr int kMaxSpanwiseModes = 16;    // Spanwise modes, --modes NXxNY

}  // namespace taifun::modes
