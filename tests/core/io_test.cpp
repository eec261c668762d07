#include "ceilsim/core/io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

std::string Tmp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "ceilsim_core_io_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(IoTest, PfmRoundTripAndBottomToTopRows) {
  ImageF img(3, 2);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = float(i) + 0.25f;
  WritePfm(Tmp("a.pfm"), img);
  const ImageF back = ReadPfm(Tmp("a.pfm"));
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 2);
  EXPECT_EQ(back.data, img.data);
  // The first stored row is the image's bottom row (PFM order).
  std::ifstream in(Tmp("a.pfm"), std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(header.substr(0, 10), "Pf\n3 2\n-1\n");
  float first;
  std::memcpy(&first, header.data() + 10, 4);
  EXPECT_EQ(first, img.at(0, 1));
}

TEST(IoTest, Png16RoundTripIn5000thsOfAMetre) {
  ImageF img(4, 3, 0.0f);
  img.at(0, 0) = 1.0f;
  img.at(3, 2) = 2.5f;
  img.at(1, 1) = 0.0002f;  // one unit
  WritePng16(Tmp("d.png"), img);
  const ImageF back = ReadPng16(Tmp("d.png"));
  ASSERT_EQ(back.width, 4);
  EXPECT_NEAR(back.at(0, 0), 1.0, 1e-7);
  EXPECT_NEAR(back.at(3, 2), 2.5, 1e-7);
  EXPECT_NEAR(back.at(1, 1), 0.0002, 1e-7);
  EXPECT_EQ(back.at(2, 0), 0.0f);
}

TEST(IoTest, Png16LargeImageSpansSeveralDeflateBlocks) {
  ImageF img(640, 480);
  for (int row = 0; row < 480; ++row)
    for (int u = 0; u < 640; ++u) img.at(u, row) = float((u + row) % 13000) / 5000.0f;
  WritePng16(Tmp("big.png"), img);
  const ImageF back = ReadPng16(Tmp("big.png"));
  for (size_t i = 0; i < img.data.size(); i += 997) ASSERT_NEAR(back.data[i], img.data[i], 1e-4);
}

std::string ReadError(ImageF (*read)(const std::string&), const std::string& path) {
  try {
    read(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A header claiming a huge image is refused before the image is allocated (before: a 20-byte
// PFM claiming 65536 x 65536 asked for 16 GiB).
TEST(IoTest, PfmSizeLimitAndTruncationBeforeAllocating) {
  std::ofstream(Tmp("huge.pfm"), std::ios::binary) << "Pf\n65536 65536\n-1\n\x01\x02\x03\x04";
  EXPECT_EQ(ReadError(ReadPfm, Tmp("huge.pfm")),
            Tmp("huge.pfm") +
                ": PFM size 65536x65536 is above the limit of 67108864 pixels (8192 x 8192)");
  std::ofstream(Tmp("short.pfm"), std::ios::binary) << "Pf\n4 4\n-1\n" << std::string(60, '\0');
  EXPECT_EQ(ReadError(ReadPfm, Tmp("short.pfm")),
            Tmp("short.pfm") + ": PFM data is truncated (64 bytes expected, 60 found)");
  std::ofstream(Tmp("exact.pfm"), std::ios::binary) << "Pf\n4 4\n-1\n" << std::string(64, '\0');
  EXPECT_EQ(ReadPfm(Tmp("exact.pfm")).data.size(), 16u);
}

TEST(IoTest, Png16SizeLimitBeforeDecoding) {
  // A 16-bit gray PGM header claiming 20000 x 20000 (stb_image reads PGM too).
  std::ofstream(Tmp("huge16.pgm"), std::ios::binary) << "P5\n20000 20000\n65535\n\x01\x02";
  EXPECT_EQ(ReadError(ReadPng16, Tmp("huge16.pgm")),
            Tmp("huge16.pgm") +
                ": the image is 20000x20000 pixels, above the limit of 67108864 pixels (8192 x "
                "8192)");
}

// Found by fuzz_png16 (fuzz/corpus/png16/timeout-pgm-header-only): 12 bytes "P56 51564156"
// are a PGM header of 6 x 5156415 (stb_image drops the last digit at the end of the file) with
// no data; stb_image returned 31 M pixels of whatever memory held, and the round trip took
// more than 10 s. A binary PGM must hold its header and a byte for each pixel it claims; a
// header that does not parse (here: no maxval) still needs 1 byte for 8256 pixels.
TEST(IoTest, Png16HeaderClaimingMorePixelsThanTheFileHoldsIsRefused) {
  std::ofstream(Tmp("header_only.pgm"), std::ios::binary) << "P56 51564156";
  EXPECT_EQ(ReadError(ReadPng16, Tmp("header_only.pgm")),
            Tmp("header_only.pgm") +
                ": the image is 6x5156415 pixels by its header, more than its 12 bytes can hold "
                "(at least 3748)");
  std::ofstream(Tmp("one_short.pgm"), std::ios::binary) << "P5 2 2 255\n" << std::string(3, 'x');
  EXPECT_EQ(ReadError(ReadPng16, Tmp("one_short.pgm")),
            Tmp("one_short.pgm") +
                ": the image is 2x2 pixels by its header, more than its 14 bytes can hold (at "
                "least 15)");
  std::ofstream(Tmp("whole.pgm"), std::ios::binary) << "P5 2 2 255\n" << std::string(4, '\x0a');
  EXPECT_NEAR(ReadPng16(Tmp("whole.pgm")).at(1, 1), 10 * 257 / 5000.0, 1e-6);
}

// Found by fuzz_png16 (fuzz/corpus/png16/crash-pnm-without-height): stb_image reads a PPM header
// without its height ("P6 55156") as a W x 0 image; it was returned as an empty image that
// WritePng16 could not write back.
TEST(IoTest, Png16WithNoPixelIsRefused) {
  std::ofstream(Tmp("noheight.ppm"), std::ios::binary) << "P6 55156 ";
  EXPECT_EQ(ReadError(ReadPng16, Tmp("noheight.ppm")),
            Tmp("noheight.ppm") + ": the image is 55156x0 pixels: it has no pixel");
}

// Found by fuzz_png16 (fuzz/corpus/png16/timeout-png-chunk-overclaim): 79 bytes, a 3 x 2 PNG
// whose IDAT chunk at byte 33 claims 0x72000016 = 1912602646 bytes. stb_image grew its buffer
// to that before reading (546 MB resident under ASan, > 10 s). Every chunk must fit in the
// file: 79 - 33 - 8 (length, type) - 4 (CRC) = 34 bytes are left for the data.
TEST(IoTest, Png16ChunkClaimingMoreThanTheFileIsRefused) {
  const std::string bytes(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x03\x00\x00"
      "\x00\x02\x10\x00\x00\x00\x00\xe8\x8f\xe5\x85\x72\x00\x00\x16\x49\x44\x41\x54\x78\x9c\x63"
      "\x60\x60\x10\xee\x30\xb8\x9c\x63\x60\x60\x10\xee\x30\xb8\x35\xc0\xc0\xf8\xff\x3f\x03\x03"
      "\x00\x15\x7d\x03\x9f\xf2\xe8\x14\xc6\xae\x42\x60\x82",
      79);
  std::ofstream(Tmp("overclaim.png"), std::ios::binary) << bytes;
  EXPECT_EQ(ReadError(ReadPng16, Tmp("overclaim.png")),
            Tmp("overclaim.png") +
                ": the image has a PNG chunk 'IDAT' at byte 33 that claims 1912602646 bytes, more "
                "than the 34 the file holds after it");
  // A PNG that ceilsim wrote, cut inside its IDAT (at byte 33, after the signature and IHDR):
  // 46 bytes leave 5 after the IDAT's length and type, 1 of them for data before the CRC.
  ImageF d(4, 3);
  for (size_t i = 0; i < d.data.size(); ++i) d.data[i] = 0.5f + 0.1f * float(i);
  WritePng16(Tmp("whole.png"), d);
  std::ifstream in(Tmp("whole.png"), std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NEAR(ReadPng16(Tmp("whole.png")).at(3, 2), 0.5 + 1.1, 1e-3);
  ASSERT_EQ(png.substr(37, 4), "IDAT");
  const unsigned length = (unsigned(uint8_t(png[33])) << 24) | (unsigned(uint8_t(png[34])) << 16) |
                          (unsigned(uint8_t(png[35])) << 8) | unsigned(uint8_t(png[36]));
  ASSERT_GT(length, 1u);
  png.resize(46);
  std::ofstream(Tmp("short.png"), std::ios::binary) << png;
  EXPECT_EQ(ReadError(ReadPng16, Tmp("short.png")),
            Tmp("short.png") + ": the image has a PNG chunk 'IDAT' at byte 33 that claims " +
                std::to_string(length) + " bytes, more than the 1 the file holds after it");
}

TEST(IoTest, PlyRoundTripWithNormalsAndCounts) {
  PointCloud c;
  c.points = {{1, 2, 3}, {-1, 0.5, 2}};
  c.normals = {{0, 0, 1}, {1, 0, 0}};
  c.counts = {3, 7};
  WritePly(Tmp("c.ply"), c);
  const PointCloud b = ReadPly(Tmp("c.ply"));
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_NEAR((b.points[1] - c.points[1]).norm(), 0.0, 1e-6);
  ASSERT_EQ(b.normals.size(), 2u);
  EXPECT_NEAR((b.normals[1] - c.normals[1]).norm(), 0.0, 1e-6);
  EXPECT_EQ(b.counts, c.counts);
}

TEST(IoTest, TumRoundTrip) {
  std::vector<StampedPose> t(2);
  t[1].timestamp = 0.1;
  t[1].pose =
      Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  WriteTum(Tmp("t.txt"), t);
  const auto b = ReadTum(Tmp("t.txt"));
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NEAR(b[1].timestamp, 0.1, 1e-9);
  EXPECT_NEAR((b[1].pose.matrix() - t[1].pose.matrix()).norm(), 0.0, 1e-8);
}

TEST(IoTest, BadFilesNameTheFile) {
  std::ofstream(Tmp("bad.txt")) << "0 1 2 3\n";
  try {
    ReadTum(Tmp("bad.txt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:1"), std::string::npos);
  }
  EXPECT_THROW(ReadPfm(Tmp("missing.pfm")), InputError);
  std::ofstream(Tmp("bad.ply")) << "ply\nformat ascii 1.0\nend_header\n";
  EXPECT_THROW(ReadPly(Tmp("bad.ply")), InputError);
}

}  // namespace
}  // namespace ceilsim
