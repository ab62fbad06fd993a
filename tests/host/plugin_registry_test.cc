#include "framework/host/plugin_registry.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "framework/host/env_instance.h"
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
  EXPECT_EQ(LoadError(file), "plugin '" + file + "' was built for ABI 2.0; this host supports ABI " + kHostAbi +
                                 " (the major version must match)");
}

TEST(PluginRegistry, RefusesNewerAbiMinor) {
  const std::string file = (kBad / "test_newer_minor.so").string();
  EXPECT_EQ(LoadError(file), "plugin '" + file + "' was built for ABI " + kNewerAbi + ", newer than this host's ABI " +
                                 kHostAbi + "; update safe-rl-bench");
}

TEST(PluginRegistry, RefusesLibraryWithoutEntrySymbol) {
  const std::string file = (kBad / "test_no_entry.so").string();
  EXPECT_EQ(LoadError(file), "'" + file + "' is not a safe-rl-bench plugin: it exports no srl_get_plugin_info()");
}

TEST(PluginRegistry, RefusesFilesThatAreNotLibraries) {
  EXPECT_NE(LoadError("/nonexistent/plugin.so").find("cannot load plugin '/nonexistent/plugin.so'"), std::string::npos);
}

TEST(PluginRegistry, RefusesIncompleteDescriptors) {
  srl_plugin_info info{
      SRL_ABI_VERSION_MAJOR, 0, sizeof(srl_plugin_info), SRL_KIND_ALGORITHM, "x", "1", "d", 0, nullptr, nullptr};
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

// A C plugin can return any integer in an enumeration field; the host reads it as an
// integer (loading it as the enum would be undefined behaviour, which the sanitizer pass
// reports) and refuses it by value.
TEST(PluginRegistry, RefusesKindsOutsideTheEnumeration) {
  const srl_component component{"x", "d", "{}"};
  srl_plugin_info info{
      SRL_ABI_VERSION_MAJOR, 0, sizeof(srl_plugin_info), SRL_KIND_ALGORITHM, "x", "1", "d", 1, &component, nullptr};
  const uint32_t raw = 3355443199u;  // outside the range of srl_plugin_kind's values
  std::memcpy(&info.kind, &raw, sizeof(raw));
  try {
    CheckDescriptor(&info, "f");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "plugin 'f' has unknown kind -939524097");
  }
  srl_env_spec spec{sizeof(srl_env_spec), 3, SRL_SPACE_BOX, 1, 0, nullptr, nullptr, 10, 1.0, 0.99, 0, nullptr, nullptr};
  std::memcpy(&spec.action_kind, &raw, sizeof(raw));
  try {
    CheckEnvSpec(spec, "e");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "environment 'e' reports an invalid spec: action_kind -939524097 is neither Box nor Discrete");
  }
}

// The cost label is read only when the plugin's struct_size covers it: a spec from a plugin
// of ABI 1.0 or 1.1 has "default", whatever lies beyond its end.
TEST(PluginRegistry, ReadsTheCostLabelOnlyWhereTheSpecHasOne) {
  const double low[1] = {-1.0}, high[1] = {1.0};
  srl_env_spec spec{sizeof(srl_env_spec), 3, SRL_SPACE_BOX, 1, 0, low, high, 10, 1.0, 0.99, 0, nullptr, "band"};
  EXPECT_EQ(CostLabel(spec), "band");
  spec.cost_label = nullptr;
  EXPECT_EQ(CostLabel(spec), "default");
  spec.cost_label = "not read";
  spec.struct_size = offsetof(srl_env_spec, cost_label);  // an ABI 1.1 plugin's spec
  EXPECT_EQ(CostLabel(spec), "default");
  EXPECT_NO_THROW(CheckEnvSpec(spec, "e"));
}

// Names become folders of run directories and columns of progress files: only plain ones
// (no '/', no '..', no separators) are accepted, and a plugin's components differ.
TEST(PluginRegistry, RefusesNamesThatAreNotPlainOrRepeated) {
  const srl_algo_api api{sizeof(srl_algo_api), nullptr, nullptr, nullptr, nullptr, nullptr};
  const auto message = [&](const char* plugin, std::vector<srl_component> components) {
    const srl_plugin_info info{SRL_ABI_VERSION_MAJOR,
                               0,
                               sizeof(srl_plugin_info),
                               SRL_KIND_ALGORITHM,
                               plugin,
                               "1",
                               "d",
                               static_cast<uint32_t>(components.size()),
                               components.data(),
                               &api};
    try {
      CheckDescriptor(&info, "f");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // a complete table is reported as incomplete only after the names pass
  EXPECT_EQ(message("ok", {{"a", "", "{}"}, {"b", "", "{}"}}), "plugin 'f' has an incomplete algorithm function table");
  EXPECT_EQ(message("../up", {{"a", "", "{}"}}),
            "plugin 'f': its name '../up' is not a plain name (1 to 64 letters, digits, '_', '-' or '.', not starting "
            "with '.')");
  for (const char* bad : {"", "a/b", "..", ".hidden", "a b", "a,b", "x\ny"}) {
    SCOPED_TRACE(bad);
    EXPECT_NE(message("ok", {{bad, "", "{}"}}).find("component name '" + std::string(bad) + "' is not a plain name"),
              std::string::npos);
  }
  const std::string too_long(65, 'a');
  EXPECT_NE(message("ok", {{too_long.c_str(), "", "{}"}}).find("is not a plain name"), std::string::npos);
  EXPECT_EQ(message("ok", {{"a", "", "{}"}, {"b", "", "{}"}, {"a", "", "{}"}}),
            "plugin 'f' has two components named 'a'");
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
// component named like a loaded one (that name is found only qualified by its plugin; the
// library's other component by its bare name).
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
  try {
    registry.Find(SRL_KIND_ALGORITHM, "ppo");
    ADD_FAILURE() << "a component two plugins provide was found by its bare name";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("algorithm 'ppo' is provided by 2 plugins: ppo:ppo ("), std::string::npos) << message;
    EXPECT_NE(message.find("shadowing:ppo ("), std::string::npos) << message;
  }
  EXPECT_STREQ(registry.Find(SRL_KIND_ALGORITHM, "ppo:ppo").plugin->info->name, "ppo");
  EXPECT_STREQ(registry.Find(SRL_KIND_ALGORITHM, "shadowing:ppo").plugin->info->name, "shadowing");
  EXPECT_STREQ(registry.Find(SRL_KIND_ALGORITHM, "shadowing_algo").plugin->info->name, "shadowing");
  EXPECT_THROW(registry.Find(SRL_KIND_ALGORITHM, "focops:ppo"), Error);  // focops has no ppo
  std::string problems;
  for (const std::string& p : registry.problems()) problems += p + "\n";
  EXPECT_NE(problems.find("notes.so"), std::string::npos) << problems;
  EXPECT_NE(problems.find("test_unresolved.so"), std::string::npos) << problems;
  EXPECT_NE(problems.find("its algorithm 'ppo' is also in"), std::string::npos) << problems;
  EXPECT_EQ(problems.find("loop.so"), std::string::npos) << "a symlink loop is no library: " << problems;
  fs::remove_all(folder);
}

}  // namespace
}  // namespace srl::host
