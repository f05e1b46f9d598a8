// Regression tests for what the libFuzzer targets of tests/fuzz found in the readers (scripts/fuzz).
// Each test names the target and the input it minimised to; the sanitizer suite of .ci/run runs
// them under AddressSanitizer, LeakSanitizer and UBSan.

#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/core/io/point_io.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <string>

namespace onering {
namespace {

// fuzz_read_mesh, its first input (the seed quad.off): every read_mesh leaked 64 bytes, because
// OpenMesh 9's omerr/omlog disconnect() never deletes its target and the reader reconnected them
// for each call. Under LeakSanitizer this test fails when the leak is back; without it, it checks
// that std::cerr is restored and that OpenMesh's messages stay out of it.
TEST(ReaderFuzzFindings, ReadMeshLeavesTheErrorStreamsAsItFoundThem) {
  test::TempDir dir;
  test::write_file(dir / "quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n4 0 1 3 2\n");
  test::write_file(dir / "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");  // OpenMesh complains
  std::streambuf* const before = std::cerr.rdbuf();
  std::ostringstream seen;
  std::cerr.rdbuf(seen.rdbuf());
  for (int i = 0; i < 50; ++i) {
    const TriangleSoup s = io::read_mesh(dir / "quad.off");
    ASSERT_EQ(s.faces.size(), 2u);
    EXPECT_THROW((void)io::read_mesh(dir / "bad.off"), InputError);
  }
  EXPECT_EQ(std::cerr.rdbuf(), seen.rdbuf());
  std::cerr.rdbuf(before);
  EXPECT_EQ(seen.str(), "") << "OpenMesh's messages must go into the error, not to std::cerr";
  try {
    (void)io::read_mesh(dir / "bad.off");
    ADD_FAILURE() << "bad.off must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.off"), std::string::npos) << e.what();
  }
}

// fuzz_read_mesh, crash-bdc83e5e (minimised to "f /1 /2 /3"): OpenMesh's OBJ reader asserts
// `!vhandles.empty()` on a face corner without a vertex number, which aborted the process. The
// face lines are now checked first: a refusal naming the line, never an abort.
TEST(ReaderFuzzFindings, ObjFaceCornersWithoutAVertexNumberAreRefusedNotAnAbort) {
  test::TempDir dir;
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
  struct Case {
    const char* face;
    const char* message;
  };
  for (const Case& c : {Case{"f /1 /2 /3", "line 6: face corner '/1'"},
                        Case{"f /11 /24/1/1 I1/3", "line 6: face corner '/11'"},
                        Case{"f 1 2 x", "line 6: face corner 'x'"},
                        Case{"f 0 1 2", "line 6: face corner '0'"},
                        Case{"f 1 2 4", "line 6: face corner '4'"},
                        Case{"f -1 -2 -4", "line 6: face corner '-4'"},
                        Case{"f 1 2", "line 6: a face needs at least 3 vertices, found 2"}}) {
    test::write_file(dir / "m.obj", vertices + c.face + "\n");
    try {
      (void)io::read_mesh(dir / "m.obj");
      ADD_FAILURE() << c.face << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.face << ": " << e.what();
    }
  }
  // The fuzzer's own input (after its selector byte), NUL bytes and all.
  const char raw[] =
      "# obj\no thing\nv 0 0 0\nv 1 0 0\n5 0 1 0\n!1 v1 0.5\n 1n0 0 v\nvtuint8 0 0\nf 1 2 3\nf /11 /24/1/1 "
      "I1/3IIIIIIIIIIIIIIIIIIIIIIII\0\0\0\0~~~~~~~\xd3~~~~~\0\0\0\0IIII/1\n";
  test::write_file(dir / "crash.obj", std::string(raw, sizeof raw - 1));
  EXPECT_THROW((void)io::read_mesh(dir / "crash.obj"), InputError);
  // Well-formed corners of every kind still read.
  test::write_file(dir / "ok.obj", vertices + "f 1/1/1 2//1 -1/1\nf 1 2 3 # a comment\n");
  EXPECT_EQ(io::read_mesh(dir / "ok.obj").faces.size(), 2u);
}

// fuzz_read_mesh, timeout-e28c2033 (an OFF file whose face count line reads "-1 4/1/1 3/1/1"):
// OpenMesh's OFF reader took the negative count as a huge unsigned one and filled memory reading a
// face that never ends. The face lines are now checked first: a refusal naming the line.
TEST(ReaderFuzzFindings, OffFacesWithABadCountAreRefusedNotReadForever) {
  test::TempDir dir;
  const std::string head = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n";
  struct Case {
    const char* face;
    const char* message;
  };
  for (const Case& c : {Case{"-1 4/1/1 3/1/1", "line 7: a face must start with its vertex count, 3..4, not '-1'"},
                        Case{"x 0 1 2", "line 7: a face must start with its vertex count"},
                        Case{"2 0 1", "line 7: a face must start with its vertex count, 3..4, not '2'"},
                        Case{"9 0 1 2", "line 7: a face must start with its vertex count, 3..4, not '9'"},
                        Case{"4 0 1 2", "line 7: a face of 4 vertices lists 3"},
                        Case{"3 0 1 4", "line 7: face vertex '4' is not a vertex number (0..3)"},
                        Case{"3 0 -1 2", "line 7: face vertex '-1'"}}) {
    test::write_file(dir / "m.off", head + c.face + "\n");
    try {
      (void)io::read_mesh(dir / "m.off");
      ADD_FAILURE() << c.face << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.face << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("m.off"), std::string::npos) << e.what();
    }
  }
  // The fuzzer's own input (after its selector byte), NUL bytes and all.
  const char raw[] =
      "OFF\n4 1 0\n0 0 0 0 F ascii 1\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0.\0\0\0\0\0\0\0"
      "0 1 0.50\n1 0 0\n0 1 0.5\n4 0 1 1\x01#0\n \n-1 4/1/1 3/1/1\nf1 4 3\n";
  test::write_file(dir / "timeout.off", std::string(raw, sizeof raw - 1));
  EXPECT_THROW((void)io::read_mesh(dir / "timeout.off"), InputError);
  // fuzz_read_mesh, oom-2ba4f5db: a line of NUL bytes and a comment before the counts. Our vertex
  // reader took NUL as a separator, this check did not, and OpenMesh got the file to itself and
  // reserved 6.8 GB. Now NUL separates here too, and a header this check cannot read is refused.
  const char nul_header[] =
      "OFF\n\0\0\0\0\0\0\0\0# comment\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n3 1 3 2\n";
  test::write_file(dir / "nul.off", std::string(nul_header, sizeof nul_header - 1));
  EXPECT_EQ(io::read_mesh(dir / "nul.off").faces.size(), 2u);
  test::write_file(dir / "counts.off", "OFF\n4 x 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n");
  EXPECT_THROW((void)io::read_mesh(dir / "counts.off"), InputError);
  // Faces with colours after the indices and comments still read.
  test::write_file(dir / "ok.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2 255 0 0\n3 1 3 2 # top\n");
  EXPECT_EQ(io::read_mesh(dir / "ok.off").faces.size(), 2u);
}

}  // namespace
}  // namespace onering
