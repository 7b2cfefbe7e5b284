// The host against fixture plugins: each failure gives its own clear error, and a good plugin's clouds,
// fields, shift, parameters, progress and log cross the C boundary intact.
#include <volchange/common/error.h>
#include <volchange/plugins/plugin.h>
#include <volchange/plugins/plugin_search.h>

#include "test_support.h"

#include <gmock/gmock.h>

#include <cstdio>
#include <cstdlib>

using namespace volchange;
using namespace volchange::plugins;
using ::testing::HasSubstr;

namespace {

std::string fixture(const std::string& name) {
  return std::string(VOLCHANGE_TEST_FIXTURE_DIR) + "/volchange_fixture_" + name + ".so";
}

std::string loadError(const std::string& path) {
  try {
    Plugin::load(path);
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    return e.what();
  }
  ADD_FAILURE() << path << " loaded";
  return {};
}

PointCloud sampleCloud() {
  PointCloud c;
  c.shift = Eigen::Vector3d(512000.0, 5403000.0, 120.0);
  for (int i = 0; i < 5; ++i) c.points.emplace_back(0.25f * i, -1.0f * i, 3.0f);
  auto& f = c.addField("intensity", FieldType::UInt16);
  for (int i = 0; i < 5; ++i) f.values[i] = 100 + i;
  return c;
}

}  // namespace

TEST(PluginHost, MissingSymbolIsNamed) {
  EXPECT_THAT(loadError(fixture("missing_entry")), HasSubstr("exports no symbol volchange_plugin_v1"));
}

TEST(PluginHost, WrongAbiVersionIsRefused) {
  const std::string e = loadError(fixture("wrong_abi"));
  EXPECT_THAT(e, HasSubstr("built for plugin ABI version 2"));
  EXPECT_THAT(e, HasSubstr("this host supports version 1"));
}

TEST(PluginHost, UnloadableFileIsNamed) {
  test::TempDir dir;
  const std::string path = dir.file("not_a_library.so");
  { std::FILE* f = std::fopen(path.c_str(), "w"); std::fputs("not ELF", f); std::fclose(f); }
  EXPECT_THAT(loadError(path), HasSubstr("cannot load the library"));
  EXPECT_THAT(loadError(dir.file("absent.so")), HasSubstr("cannot load the library"));
}

TEST(PluginHost, PluginErrorComesBackAsMessage) {
  auto plugin = Plugin::load(fixture("failing"));
  const PointCloud cloud = sampleCloud();
  try {
    plugin->run("fail", {&cloud});
    FAIL() << "the action succeeded";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("plugin failing, action fail: the survey has no overlap with the reference"));
  }
}

TEST(PluginHost, ExceptionInsideSdkPluginBecomesMessage) {
  auto plugin = Plugin::load(fixture("translate"));
  const PointCloud cloud = sampleCloud();
  RunOptions options;
  options.params["fail"] = "true";
  try {
    plugin->run("translate", {&cloud}, options);
    FAIL() << "the action succeeded";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("asked to fail"));
  }
}

TEST(PluginHost, DescriptorIsRead) {
  auto plugin = Plugin::load(fixture("translate"));
  const PluginInfo& info = plugin->info();
  EXPECT_EQ(info.name, "translate");
  EXPECT_EQ(info.abi_version, VOLCHANGE_PLUGIN_ABI_VERSION);
  ASSERT_EQ(info.actions.size(), 1u);
  const ActionInfo& a = info.actions[0];
  ASSERT_EQ(a.params.size(), 3u);
  EXPECT_EQ(a.params[0].name, "dx");
  EXPECT_EQ(a.params[0].type, VC_PARAM_DOUBLE);
  EXPECT_TRUE(a.params[0].has_range);
  EXPECT_DOUBLE_EQ(a.params[0].max, 100.0);
  EXPECT_FALSE(a.params[2].has_range);
  ASSERT_EQ(a.outputs.size(), 1u);
  EXPECT_EQ(a.outputs[0].fields, std::vector<std::string>{"moved"});
}

TEST(PluginHost, CloudsCrossTheBoundaryIntact) {
  auto plugin = Plugin::load(fixture("translate"));
  const PointCloud cloud = sampleCloud();
  RunOptions options;
  options.params["dx"] = "2";
  std::vector<std::string> logs;
  int progress_calls = 0;
  options.progress = [&](const std::string& stage, double) { EXPECT_EQ(stage, "translate"); return ++progress_calls > 0; };
  options.log = [&](vc_log_level, const std::string& m) { logs.push_back(m); };
  const RunOutput out = plugin->run("translate", {&cloud}, options);
  const PointCloud& moved = out.cloud("moved");
  EXPECT_EQ(moved.shift, cloud.shift);
  ASSERT_EQ(moved.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_DOUBLE_EQ(moved.global(i).x(), cloud.global(i).x() + 2.0);
    EXPECT_DOUBLE_EQ(moved.global(i).y(), cloud.global(i).y());
  }
  ASSERT_NE(moved.field("intensity"), nullptr);
  EXPECT_EQ(moved.field("intensity")->values, cloud.field("intensity")->values);
  EXPECT_EQ(moved.field("intensity")->type, FieldType::UInt16);
  ASSERT_NE(moved.field("moved"), nullptr);
  EXPECT_EQ(moved.field("moved")->type, FieldType::UInt8);
  EXPECT_EQ(out.value("points"), 5.0);
  EXPECT_EQ(out.report, "translated");
  EXPECT_EQ(progress_calls, 4);
  EXPECT_EQ(logs, std::vector<std::string>{"moved 5 points"});
}

TEST(PluginHost, CancellationStopsTheAction) {
  auto plugin = Plugin::load(fixture("translate"));
  const PointCloud cloud = sampleCloud();
  RunOptions options;
  int calls = 0;
  options.progress = [&](const std::string&, double) { return ++calls < 2; };
  EXPECT_THROW(plugin->run("translate", {&cloud}, options), Cancelled);
  EXPECT_EQ(calls, 2);
}

TEST(PluginHost, ParametersAreCheckedAgainstTheDeclaration) {
  auto plugin = Plugin::load(fixture("translate"));
  const PointCloud cloud = sampleCloud();
  auto errorFor = [&](const std::string& k, const std::string& v) -> std::string {
    RunOptions o;
    o.params[k] = v;
    try {
      plugin->run("translate", {&cloud}, o);
    } catch (const Error& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_THAT(errorFor("dx", "abc"), HasSubstr("parameter 'dx': 'abc' is not a number"));
  EXPECT_THAT(errorFor("dx", "1e3"), HasSubstr("parameter 'dx': 1e3 is outside [-100, 100]"));
  EXPECT_THAT(errorFor("steps", "2.5"), HasSubstr("is not an integer"));
  EXPECT_THAT(errorFor("fail", "maybe"), HasSubstr("is not true or false"));
  EXPECT_THAT(errorFor("radius", "1"), HasSubstr("unknown parameter 'radius' (known: dx, steps, fail)"));
  EXPECT_THAT(errorFor("dx", "-3"), HasSubstr("accepted"));
}

TEST(PluginHost, InputsAndActionsAreChecked) {
  auto plugin = Plugin::load(fixture("translate"));
  const PointCloud cloud = sampleCloud();
  EXPECT_THROW(plugin->run("translate", {}), Error);
  EXPECT_THROW(plugin->run("translate", {&cloud, &cloud}), Error);
  try {
    plugin->run("rotate", {&cloud});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no action 'rotate' (it has: translate)"));
  }
}

TEST(PluginSearch, DiscoveryReportsBadLibrariesAndKeepsGoodOnes) {
  const Discovery d = discoverPlugins({VOLCHANGE_TEST_FIXTURE_DIR, "/nonexistent"});
  std::vector<std::string> names;
  for (const auto& p : d.plugins) names.push_back(p->info().name);
  EXPECT_EQ(names, (std::vector<std::string>{"failing", "translate"}));
  ASSERT_EQ(d.errors.size(), 2u);
  EXPECT_THAT(d.errors[0], HasSubstr("volchange_fixture_missing_entry.so"));
  EXPECT_THAT(d.errors[1], HasSubstr("volchange_fixture_wrong_abi.so"));
}

TEST(PluginSearch, EnvironmentComesFirstThenInstallDirs) {
  setenv("VOLCHANGE_PLUGIN_PATH", "/a:/b::/a", 1);
  const auto path = pluginSearchPath();
  unsetenv("VOLCHANGE_PLUGIN_PATH");
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path[0], "/a");
  EXPECT_EQ(path[1], "/b");
  EXPECT_THAT(path[2], HasSubstr("lib/volchange/plugins"));
}

TEST(PluginSearch, FindByNameOrPath) {
  EXPECT_EQ(findPlugin("translate", {VOLCHANGE_TEST_FIXTURE_DIR})->info().name, "translate");
  EXPECT_EQ(findPlugin(fixture("failing"))->info().name, "failing");
  try {
    findPlugin("nosuch", {VOLCHANGE_TEST_FIXTURE_DIR});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no plugin named 'nosuch'"));
    EXPECT_THAT(e.what(), HasSubstr("found: failing, translate"));
  }
}
