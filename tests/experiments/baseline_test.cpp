// `staygo reproduce` is byte-identical to the output before the settings-model refactor
// (issue 13): the experiments' CSVs, summary.json (but its wall time), the V1/V2 rows of the
// report and the validation timelines. A change of results must be on purpose: update these
// hashes in the commit that explains why.
//
// Expected hashes: produced by main at commit c7fc384 (before the settings model landed; the
// CSVs and the V1/V2 rows are also those of 2cb4c55, the refactor's first base), `staygo
// reproduce --out DIR` and `staygo validate v1|v2 --json`, hashed with sha256sum (summary.json
// without its "wall_time_s" line; report.md's lines starting "| V1" or "| V2").
// Changed on purpose since: E4.csv and E5.csv gained the adaptive policy's rows after the
// paper's (issue 10; without the `,adaptive,` rows both equal c7fc384's byte for byte), and
// summary.json its policy_ri / policy_ri_changing entries and the change day's RI of learned
// and adaptive. E1-E3 and the V1/V2 rows are c7fc384's. The adaptive rows and entries changed
// again when the adaptive policy learnt its mission hazard and took new defaults, and when its
// change chain gained local changes, and when its decisions gained the guard (model item 8)
// (src/policies/README.md; the paper's rows of E4/E5 are
// still c7fc384's).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

namespace {

// The first word sha256sum prints for the output of `command` (run by /bin/sh).
std::string sha256_of_output(const std::string& command) {
  std::FILE* pipe = ::popen((command + " | sha256sum").c_str(), "r");
  if (!pipe) return "popen failed";
  char buffer[128] = {};
  std::string out;
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int rc = ::pclose(pipe);
  if (rc != 0) return "exit status " + std::to_string(rc);
  return out.substr(0, out.find(' '));
}

TEST(Baseline, ReproduceIsByteIdenticalToThePreRefactorOutput) {
  const auto out = (std::filesystem::temp_directory_path() / "staygo_baseline_test").string();
  std::filesystem::remove_all(out);
  const std::string staygo = STAYGO_BINARY;
  ASSERT_EQ(std::system((staygo + " reproduce --quiet --jobs 2 --out " + out).c_str()), 0);
  const std::map<std::string, std::string> expected{
      {"E1.csv", "a4117a5935df7fbe2e45528003a7ee2f19b6c9251809c5d392c449da92b8b668"},
      {"E2.csv", "a4c8027e03772a7fe4e56d6ba8fee3b4431597e7de0741747c64b633f58d2401"},
      {"E3.csv", "70ca52ea62f29d0dd444be506e346dbe92b5f454697eea91b76d53ef15a91f38"},
      {"E4.csv", "37239824abe7f4ab88a166b7abddb848d1fdb084ea3c1642d5c0f0e9a44a2988"},
      {"E5.csv", "5af7a1d1cfcdfbe868c6e7b4b08b96cb1fc32b7a7ea8e9c44e9d5c69369c3941"},
  };
  for (const auto& [file, hash] : expected)
    EXPECT_EQ(sha256_of_output("cat " + out + "/" + file), hash) << file;
  EXPECT_EQ(sha256_of_output("grep -v '\"wall_time_s\"' " + out + "/summary.json"),
            "a34cb65aec305554cd42f7127e34b743200cee16fee2315d1c02e263bbb8da02");
  EXPECT_EQ(sha256_of_output("grep '^| V[12]' " + out + "/report.md"),
            "3a315466f6d8e07c6987d8cd48daebde37b2571244cdbba57560f9ccf0cf929c");
  std::filesystem::remove_all(out);
}

TEST(Baseline, ValidationTimelinesAreByteIdenticalToThePreRefactorOutput) {
  const std::string staygo = STAYGO_BINARY;
  EXPECT_EQ(sha256_of_output(staygo + " validate v1 --json"),
            "36bd86eb46c2f6124a1145cd2e4a8b7ddaf23d99bbbf2ab028bc692a62aa9793");
  EXPECT_EQ(sha256_of_output(staygo + " validate v2 --json"),
            "321c84e29a42aa3269aea3e8c866aaa05c267fcbe24e4249c9f1f8e5e7e69a0c");
}

}  // namespace
