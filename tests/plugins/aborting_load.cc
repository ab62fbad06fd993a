// A library whose load-time code aborts the process: every command that scans its folder
// must survive it and say which library it left out.
#include <cstdlib>

namespace {

[[gnu::constructor]] void AbortOnLoad() { std::abort(); }

}  // namespace
