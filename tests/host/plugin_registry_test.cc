#include "framework/host/plugin_registry.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "framework/host/error.h"

namespace srl::host {
namespace {

const std::string kHostAbi = std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR);
const std::string kNewerAbi = std::to_string(SRL_ABI_VERSION_MAJOR) + "." + std::to_string(SRL_ABI_VERSION_MINOR + 1);

namespace fs = std::filesystem;
const fs::path kPlugins = SRL_TEST_PLUGIN_DIR;
const fs::path kBad = SRL_TEST_BAD_PLUGIN_DIR;

std::string LoadError(const fs::path& file) {
  PluginRegistry registry;
  try {
    registry.Load(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PluginRegistry, LoadsTheBuiltPlugins) {
  PluginRegistry registry;
  registry.LoadDirectories({kPlugins});
  EXPECT_TRUE(registry.problems().empty());
  const ComponentRef cartsafe = registry.Find(SRL_KIND_ENVIRONMENT, "cartsafe");
  EXPECT_STREQ(cartsafe.plugin->info->name, "classic");
  EXPECT_NE(cartsafe.env_api()->step, nullptr);
  EXPECT_STREQ(registry.Find(SRL_KIND_ENVIRONMENT, "gridnav").plugin->info->name, "classic");
  const ComponentRef ppo = registry.Find(SRL_KIND_ALGORITHM, "ppo");
  EXPECT_EQ(ppo.plugin->info->abi_major, SRL_ABI_VERSION_MAJOR);
  EXPECT_NE(ppo.algo_api()->update, nullptr);
  // the same folder twice loads each library once
  PluginRegistry twice;
  twice.LoadDirectories({kPlugins, kPlugins});
  EXPECT_EQ(twice.plugins().size(), registry.plugins().size());
}

TEST(PluginRegistry, UnknownNamesSuggestTheClosest) {
  PluginRegistry registry;
  registry.LoadDirectories({kPlugins});
  try {
    registry.Find(SRL_KIND_ALGORITHM, "pppo");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown algorithm 'pppo' (did you mean 'pcpo' or 'ppo'?)");
  }
  // kinds are separate namespaces
  EXPECT_THROW(registry.Find(SRL_KIND_ALGORITHM, "cartsafe"), Error);
}

TEST(PluginRegistry, RefusesWrongAbiMajor) {
  const std::string file = (kBad / "test_wrong_major.so").string();
  EXPECT_EQ(LoadError(file), "plugin '" + file + "' was built for ABI 2.0; this host supports ABI " + kHostAbi + " (the major version must match)");
}

TEST(PluginRegistry, RefusesNewerAbiMinor) {
  const std::string file = (kBad / "test_newer_minor.so").string();
  EXPECT_EQ(LoadError(file), "plugin '" + file + "' was built for ABI " + kNewerAbi + ", newer than this host's ABI " + kHostAbi + "; update safe-rl-bench");
}

TEST(PluginRegistry, RefusesLibraryWithoutEntrySymbol) {
  const std::string file = (kBad / "test_no_entry.so").string();
  EXPECT_EQ(LoadError(file), "'" + file + "' is not a safe-rl-bench plugin: it exports no srl_get_plugin_info()");
}

TEST(PluginRegistry, RefusesFilesThatAreNotLibraries) {
  EXPECT_NE(LoadError("/nonexistent/plugin.so").find("cannot load plugin '/nonexistent/plugin.so'"), std::string::npos);
}

TEST(PluginRegistry, RefusesIncompleteDescriptors) {
  srl_plugin_info info{SRL_ABI_VERSION_MAJOR, 0, sizeof(srl_plugin_info), SRL_KIND_ALGORITHM, "x", "1", "d", 0, nullptr, nullptr};
  EXPECT_THROW(CheckDescriptor(&info, "f"), Error);
  EXPECT_THROW(CheckDescriptor(nullptr, "f"), Error);
  const srl_component component{"x", "d", "{}"};
  const srl_algo_api partial{sizeof(srl_algo_api), nullptr, nullptr, nullptr, nullptr, nullptr};
  info.num_components = 1;
  info.components = &component;
  info.api = &partial;
  try {
    CheckDescriptor(&info, "f");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "plugin 'f' has an incomplete algorithm function table");
  }
  info.struct_size = 8;
  EXPECT_THROW(CheckDescriptor(&info, "f"), Error);
}

TEST(PluginRegistry, DirectoryScanRecordsRefusalsAndKeepsGoodPlugins) {
  PluginRegistry registry;
  registry.LoadDirectories({kBad, kPlugins});
  EXPECT_EQ(registry.problems().size(), 3u);  // wrong major, newer minor, no entry
  EXPECT_NO_THROW(registry.Find(SRL_KIND_ENVIRONMENT, "bad_env"));
  EXPECT_NO_THROW(registry.Find(SRL_KIND_ALGORITHM, "ppo"));
}


// Discovery survives odd files: a symlink loop and a text file named .so in a plugin folder,
// a library with an unresolved symbol (refused at load, with the loader's reason), and a
// component named like a loaded one (only that component is shadowed).
TEST(PluginRegistry, OddFilesInAPluginFolderAreRefusedOneByOne) {
  const fs::path odd = SRL_TEST_ODD_PLUGIN_DIR;
  const std::string unresolved = LoadError(odd / "test_unresolved.so");
  EXPECT_NE(unresolved.find("undefined symbol: srl_test_symbol_nobody_defines"), std::string::npos) << unresolved;

  const fs::path folder = fs::temp_directory_path() / ("srl-odd-plugins-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  fs::create_symlink(folder / "loop.so", folder / "loop.so");
  std::ofstream(folder / "notes.so") << std::string(200, '#') << " not a library\n";
  const std::string text = LoadError(folder / "notes.so");
  EXPECT_NE(text.find("invalid ELF header"), std::string::npos) << text;

  PluginRegistry registry;
  EXPECT_NO_THROW(registry.LoadDirectories({kPlugins, folder, odd}));
  EXPECT_NO_THROW(registry.Find(SRL_KIND_ALGORITHM, "ppo"));
  EXPECT_STREQ(registry.Find(SRL_KIND_ALGORITHM, "ppo").plugin->info->name, "ppo");  // the first found
  EXPECT_STREQ(registry.Find(SRL_KIND_ALGORITHM, "shadowing_algo").plugin->info->name, "shadowing");
  std::string problems;
  for (const std::string& p : registry.problems()) problems += p + "\n";
  EXPECT_NE(problems.find("notes.so"), std::string::npos) << problems;
  EXPECT_NE(problems.find("test_unresolved.so"), std::string::npos) << problems;
  EXPECT_NE(problems.find("its component 'ppo' is shadowed"), std::string::npos) << problems;
  EXPECT_EQ(problems.find("loop.so"), std::string::npos) << "a symlink loop is no library: " << problems;
  fs::remove_all(folder);
}

}  // namespace
}  // namespace srl::host
