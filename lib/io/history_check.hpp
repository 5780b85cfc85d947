#pragma once
// The one validation of a history file that every reader runs first (taifun-analyze through
// read_history, taifun-surface through read_history_model, taifun-export through export_text),
// so that no tool accepts what another refuses:
//   * taifun_file_kind = "history" (Error(Input); an admittance or map file is not a history),
//     taifun_schema_version, when present, one this build reads (kHistorySchemaVersion);
//   * every dataset against its dimensions (io/detail/layout_check.hpp; Error(Io));
//   * time finite and strictly increasing; x (the plot points' xi) finite in [0, 1];
//     mode_m in 1..kMaxStreamwiseModes and mode_n in 1..kMaxSpanwiseModes (lib/modes/limits.hpp),
//     mode_n = 1 for the 2-D panel (Error(Input), naming the dataset and the first bad value).
// w and q may hold non-finite values: a diverged run keeps the states it reached.
#include "h5/hdf5.hpp"

namespace taifun::io {

void check_history(const File& f);

}  // namespace taifun::io
