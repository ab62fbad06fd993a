#include "run_directory.h"

#include <unistd.h>

#include "error.h"

namespace srl::host {

std::filesystem::path DefaultRunDirectory(const std::filesystem::path& base, const std::string& env,
                                          const std::string& algo, uint64_t seed) {
  return base / env / algo / ("seed-" + std::to_string(seed));
}

void CheckCreatable(const std::filesystem::path& root) {
  std::error_code ec;
  if (std::filesystem::exists(root, ec)) {
    throw Error("output directory '" + root.string() +
                "' already exists; pass --resume " + root.string() + " to continue it, or choose another --out");
  }
  // the nearest existing ancestor must be a writable directory
  std::filesystem::path ancestor = std::filesystem::absolute(root, ec).parent_path();
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  if (ancestor.empty() || !std::filesystem::is_directory(ancestor, ec)) {
    throw Error("cannot create output directory '" + root.string() + "': no existing parent directory");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw Error("cannot create output directory '" + root.string() + "': '" + ancestor.string() +
                "' is not writable");
  }
}

void CreateRunDirectory(const RunPaths& paths) {
  CheckCreatable(paths.root);
  std::error_code ec;
  std::filesystem::create_directories(paths.checkpoint_dir(), ec);
  if (ec) throw Error("cannot create output directory '" + paths.root.string() + "': " + ec.message());
}

void CheckResumable(const RunPaths& paths) {
  std::error_code ec;
  if (!std::filesystem::is_directory(paths.root, ec)) {
    throw Error("cannot resume '" + paths.root.string() + "': no such run directory");
  }
  if (!std::filesystem::exists(paths.config(), ec)) {
    throw Error("cannot resume '" + paths.root.string() + "': it has no config.json");
  }
  if (!std::filesystem::exists(paths.checkpoint(), ec)) {
    throw Error("cannot resume '" + paths.root.string() + "': it has no complete checkpoint (" +
                paths.checkpoint().string() + " is missing)");
  }
}

}  // namespace srl::host
