// robopack import-order: the neutral external order format converted to robopack's.
#include "cli_runner.hpp"

#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;
using robopack::test::run_cli;
using robopack::test::temp_dir;

namespace {
const fs::path kExternal = fs::path(ROBOPACK_SOURCE_DIR) / "examples" / "external";
}  // namespace

TEST(ImportOrder, WritesAnOrderThatStatesItsUnitsAndPlans) {
  const fs::path dir = temp_dir("import-order");
  const fs::path in = kExternal / "order_0101.json";
  const robopack::test::CliResult r = run_cli({"import-order", in.string(), "-o", (dir / "o.json").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + (dir / "o.json").string() + ": 10 items, container 450 x 350 x 250 mm"),
            std::string::npos) << r.out;
  const json o = json::parse(robopack::io::read_text_file(dir / "o.json"));
  EXPECT_EQ(o.at("units"), "mm");
  EXPECT_EQ(o.at("mass_units"), "g");
  EXPECT_EQ(o.at("name"), "order_0101");
  EXPECT_EQ(o.at("rules").size(), 3u);
  const robopack::test::CliResult p =
      run_cli({"plan", (dir / "o.json").string(), "-o", (dir / "plan.json").string()});
  EXPECT_NE(p.code, 1) << p.err;
  EXPECT_TRUE(fs::exists(dir / "plan.json"));
  // Without -o the order goes to standard output; --name names it.
  const robopack::test::CliResult s = run_cli({"import-order", in.string(), "--name", "shop 42"});
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(json::parse(s.out).at("name"), "shop 42");
}

TEST(ImportOrder, NeverOverwritesItsInputAndWritesNothingOnError) {
  const fs::path dir = temp_dir("import-order-errors");
  const fs::path in = dir / "external.json";
  fs::copy_file(kExternal / "order_0100.json", in);
  const std::string before = robopack::io::read_text_file(in);
  const robopack::test::CliResult same = run_cli({"import-order", in.string(), "-o", in.string()});
  EXPECT_EQ(same.code, 1);
  EXPECT_NE(same.err.find("is the input file"), std::string::npos) << same.err;
  EXPECT_EQ(robopack::io::read_text_file(in), before);

  robopack::io::write_text_file(dir / "bad.json", R"({"container": [300, 200, 100], "rules": "paper",
    "items": [{"id": "a", "size": [100, 50, 400], "mass_g": 10, "types": []}]})");
  const robopack::test::CliResult big =
      run_cli({"import-order", (dir / "bad.json").string(), "-o", (dir / "out.json").string()});
  EXPECT_EQ(big.code, 1);
  EXPECT_NE(big.err.find("bad.json: items[0]: item 'a'"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find("larger than the container"), std::string::npos) << big.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}
