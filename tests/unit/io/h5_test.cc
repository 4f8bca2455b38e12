#include "seedbed/io/h5.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "seedbed/core/error.h"
#include "tests/unit/io/temp_dir.h"

namespace seedbed::io {
namespace {

using testing::TempDir;

// Runs `fn`, expects seedbed::Error, and returns its message.
template <class Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected seedbed::Error";
  return "";
}

#define EXPECT_ERROR_HAS(stmt, text)                       \
  do {                                                     \
    const std::string msg_ = ErrorOf([&] { stmt; });       \
    EXPECT_NE(msg_.find(text), std::string::npos) << msg_; \
  } while (false)

TEST(H5, NumericVectorsAndMatricesRoundTrip) {
  TempDir dir;
  const std::string path = dir.File("data.h5");
  const std::vector<double> d{1.5, -2.25, 1e-300, std::numeric_limits<double>::max()};
  const std::vector<std::int64_t> i64{std::numeric_limits<std::int64_t>::min(), 0, 42};
  const std::vector<std::int32_t> i32{-7, 7};
  const std::vector<std::uint8_t> u8{0, 128, 255};
  const std::vector<double> positions{0, 1, 2, 3, 4, 5};    // 2 x 3
  const std::vector<double> quats{1, 0, 0, 0, 0, 1, 0, 0};  // 2 x 4
  {
    H5File f = H5File::Create(path);
    f.WriteVector("v/double", d);
    f.WriteVector("v/int64", i64);
    f.WriteVector("v/int32", i32);
    f.WriteVector("v/uint8", u8);
    f.WriteMatrix("m/position", positions, 2, 3);
    f.WriteMatrix("/m/orientation", quats, 2, 4);
    f.WriteScalar("m/count", std::int64_t{2});
    f.WriteVector("v/empty", std::vector<double>{});
    f.Close();
  }
  H5File f = H5File::OpenRead(path);
  EXPECT_FALSE(f.Writable());
  EXPECT_EQ(f.ReadVector<double>("v/double"), d);
  EXPECT_EQ(f.ReadVector<std::int64_t>("/v/int64"), i64);
  EXPECT_EQ(f.ReadVector<std::int32_t>("v/int32"), i32);
  EXPECT_EQ(f.ReadVector<std::uint8_t>("v/uint8", 3), u8);
  EXPECT_TRUE(f.ReadVector<double>("v/empty").empty());
  const Matrix<double> p = f.ReadMatrix<double>("m/position", 3);
  EXPECT_EQ(p.rows, 2u);
  EXPECT_EQ(p.cols, 3u);
  EXPECT_EQ(p(1, 2), 5.0);
  EXPECT_EQ(f.ReadMatrix<double>("m/orientation", 4, 2).data, quats);
  EXPECT_EQ(f.ReadScalar<std::int64_t>("m/count"), 2);
  const Array<double> a = f.ReadArray<double>("m/position");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{2, 3}));
  // Integer widths convert when the values fit.
  EXPECT_EQ(f.ReadVector<std::int64_t>("v/int32"), (std::vector<std::int64_t>{-7, 7}));
  EXPECT_EQ(f.OpenDataset("m/orientation").Shape(), (std::vector<std::size_t>{2, 4}));
}

TEST(H5, ShapeAndTypeChecksNameTheDataset) {
  TempDir dir;
  const std::string path = dir.File("shape.h5");
  H5File f = H5File::Create(path);
  f.WriteMatrix("m", std::vector<double>{0, 1, 2, 3, 4, 5}, 2, 3);
  f.WriteVector("big", std::vector<std::int64_t>{300});
  f.WriteVector("ints", std::vector<std::int32_t>{1, 2});
  EXPECT_ERROR_HAS(f.ReadVector<double>("m"),
                   "shape.h5: /m: expected a 1-D dataset, found shape 2 x 3");
  EXPECT_ERROR_HAS(f.ReadMatrix<double>("m", 4), "/m: has 3 columns, expected 4");
  EXPECT_ERROR_HAS(f.ReadMatrix<double>("m", 3, 5), "/m: has 2 rows, expected 5");
  EXPECT_ERROR_HAS(f.ReadVector<std::int32_t>("ints", 3), "/ints: has 2 elements, expected 3");
  EXPECT_ERROR_HAS(f.ReadScalar<double>("m"), "expected a single value");
  EXPECT_ERROR_HAS(f.ReadMatrix<std::int64_t>("m"), "/m: stored as floating-point data");
  EXPECT_ERROR_HAS(f.ReadVector<double>("ints"), "/ints: stored as integer data");
  // 300 does not fit in uint8: an error, not a clipped 255.
  EXPECT_ERROR_HAS(f.ReadVector<std::uint8_t>("big"), "/big: cannot read as uint8");
  EXPECT_ERROR_HAS(f.WriteMatrix("bad", std::vector<double>{1, 2, 3}, 2, 2),
                   "/bad: 3 values given for shape 2 x 2");
  EXPECT_ERROR_HAS(f.WriteVector("m", std::vector<double>{1}), "/m: already exists");
  f.Delete("m");
  EXPECT_FALSE(f.Exists("m"));
  EXPECT_NO_THROW(f.WriteVector("m", std::vector<double>{1}));
}

TEST(H5, GroupsWithIntermediatesExistsAndMissingObjects) {
  TempDir dir;
  const std::string path = dir.File("pass.h5");
  H5File f = H5File::Create(path);
  Group c = f.CreateGroup("a/b/c");
  EXPECT_EQ(c.Path(), "/a/b/c");
  EXPECT_TRUE(f.Exists("a"));
  EXPECT_TRUE(f.IsGroup("/a/b"));
  EXPECT_FALSE(f.Exists("a/x/y"));
  EXPECT_FALSE(f.Exists("nothing"));
  c.WriteVector("d", std::vector<double>{1});
  EXPECT_TRUE(f.IsDataset("a/b/c/d"));
  EXPECT_FALSE(f.IsGroup("a/b/c/d"));
  EXPECT_FALSE(f.Exists("a/b/c/d/e"));  // below a dataset
  Group b = f.OpenGroup("a/b");
  EXPECT_EQ(b.Children(), std::vector<std::string>{"c"});
  f.CreateGroup("a/z");
  f.CreateGroup("a/m");
  EXPECT_EQ(f.OpenGroup("a").Children(), (std::vector<std::string>{"b", "m", "z"}));
  EXPECT_EQ(b.OpenDataset("c/d").Path(), "/a/b/c/d");
  EXPECT_EQ(f.RequireGroup("a/b").Path(), "/a/b");
  EXPECT_EQ(f.RequireGroup("sensors/roller").Path(), "/sensors/roller");
  EXPECT_ERROR_HAS(f.CreateGroup("a/b"), "pass.h5: /a/b: already exists");
  EXPECT_ERROR_HAS(f.OpenDataset("/sensors/roller/force"),
                   "pass.h5: /sensors/roller/force: dataset not found");
  EXPECT_ERROR_HAS(f.OpenGroup("a/missing"), "pass.h5: /a/missing: group not found");
  EXPECT_ERROR_HAS(f.OpenGroup("a/b/c/d"), "/a/b/c/d: is not a group");
  EXPECT_ERROR_HAS(f.OpenDataset("a/b"), "/a/b: is not a dataset");
  EXPECT_ERROR_HAS(f.ReadVector<double>("sensors/roller/force"), "dataset not found");
  EXPECT_ERROR_HAS(f.OpenGroup("a/../b"), "not allowed");
  EXPECT_ERROR_HAS(f.Delete("nope"), "/nope: not found");
}

TEST(H5, StringsFixedAndVariableUtf8) {
  TempDir dir;
  const std::string path = dir.File("strings.h5");
  const std::string utf8 = "Bodenverdichtung \xC2\xB5 = 0.33 \xE2\x80\x93 ok";
  const std::vector<std::string> list{"round", "", "bent clod", utf8};
  {
    H5File f = H5File::Create(path);
    f.WriteString("config", "seed: 42\nroller:\n  speed_mps: 1\n");
    f.WriteString("fixed", utf8, StringLayout::kFixed);
    f.WriteString("empty_fixed", "", StringLayout::kFixed);
    f.WriteStrings("names_var", list);
    f.WriteStrings("names_fixed", list, StringLayout::kFixed);
    f.WriteStrings("none", {});
    f.WriteVector("numbers", std::vector<double>{1});
    f.Close();
  }
  H5File f = H5File::OpenRead(path);
  EXPECT_EQ(f.ReadString("config"), "seed: 42\nroller:\n  speed_mps: 1\n");
  EXPECT_EQ(f.ReadString("fixed"), utf8);
  EXPECT_EQ(f.ReadString("empty_fixed"), "");
  EXPECT_EQ(f.ReadStrings("names_var"), list);
  EXPECT_EQ(f.ReadStrings("names_fixed"), list);
  EXPECT_TRUE(f.ReadStrings("none").empty());
  EXPECT_EQ(f.OpenDataset("names_fixed").Type().type_class, ElementType::Class::kString);
  EXPECT_ERROR_HAS(f.ReadString("names_var"), "/names_var: holds 4 strings, expected one");
  EXPECT_ERROR_HAS(f.ReadString("numbers"), "/numbers: is not a string");
}

TEST(H5, AttributesOnGroupsDatasetsAndRoot) {
  TempDir dir;
  const std::string path = dir.File("attrs.h5");
  {
    H5File f = H5File::Create(path);
    f.SetAttribute("seed", std::int64_t{12345});
    f.SetAttribute("seed", 7);  // replaces
    f.SetAttribute("version", "0.1.0");
    {
      Group g = f.CreateGroup("roller");
      g.SetAttribute("radius_m", 0.115);
      g.SetAttribute("edges", std::vector<double>{0.6, 0.3, 0.2});
      g.SetAttribute("ids", std::vector<std::int64_t>{1, 2, 3});
      g.SetAttribute("labels", std::vector<std::string>{"x", "y"});
      g.SetAttribute("fixed_labels", std::vector<std::string>{"periodic", "none"},
                     StringLayout::kFixed);
      g.WriteVector("force", std::vector<double>{1, 2, 3}).SetAttribute("unit", "N");
    }
    f.Close();
  }
  H5File f = H5File::OpenRead(path);
  EXPECT_EQ(f.Attribute<std::int64_t>("seed"), 7);
  EXPECT_EQ(f.Attribute<std::string>("version"), "0.1.0");
  const Group g = f.OpenGroup("roller");
  EXPECT_EQ(g.Attribute<double>("radius_m"), 0.115);
  EXPECT_EQ(g.Attribute<std::vector<double>>("radius_m"), std::vector<double>{0.115});
  EXPECT_EQ(g.Attribute<std::vector<double>>("edges"), (std::vector<double>{0.6, 0.3, 0.2}));
  EXPECT_EQ(g.Attribute<std::vector<std::int64_t>>("ids"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(g.Attribute<std::vector<std::string>>("labels"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(g.Attribute<std::vector<std::string>>("fixed_labels"),
            (std::vector<std::string>{"periodic", "none"}));
  EXPECT_EQ(f.OpenDataset("roller/force").Attribute<std::string>("unit"), "N");
  EXPECT_TRUE(g.HasAttribute("edges"));
  EXPECT_FALSE(g.HasAttribute("nope"));
  EXPECT_EQ(g.AttributeNames(),
            (std::vector<std::string>{"edges", "fixed_labels", "ids", "labels", "radius_m"}));
  EXPECT_ERROR_HAS(g.Attribute<double>("nope"), "attrs.h5: /roller attribute 'nope': not found");
  EXPECT_ERROR_HAS(g.Attribute<double>("edges"), "holds 3 values, expected one");
  EXPECT_ERROR_HAS(g.Attribute<std::int64_t>("radius_m"), "is not an integer value");
  EXPECT_ERROR_HAS(g.Attribute<double>("ids"), "is not a floating-point value");
  EXPECT_ERROR_HAS(g.Attribute<std::string>("radius_m"), "is not a string");
}

TEST(H5, GzipCompressedDatasetRoundTripsAndIsSmaller) {
  TempDir dir;
  std::vector<double> values(200000);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i % 100);
  {
    H5File plain = H5File::Create(dir.File("plain.h5"));
    plain.WriteMatrix("x", values, values.size() / 4, 4);
    plain.Close();
    H5File packed = H5File::Create(dir.File("packed.h5"));
    packed.WriteMatrix("x", values, values.size() / 4, 4, {.gzip_level = 6});
    packed.Close();
  }
  EXPECT_LT(std::filesystem::file_size(dir.File("packed.h5")) * 10,
            std::filesystem::file_size(dir.File("plain.h5")));
  EXPECT_EQ(H5File::OpenRead(dir.File("packed.h5")).ReadMatrix<double>("x", 4).data, values);
  H5File f = H5File::Create(dir.File("bad.h5"));
  EXPECT_ERROR_HAS(f.WriteVector("x", values, {.gzip_level = 12}), "gzip level 12 is not in 0..9");
}

TEST(H5, MissingTextAndTruncatedFilesGiveClearErrors) {
  TempDir dir;
  EXPECT_ERROR_HAS(H5File::OpenRead(dir.File("absent.h5")), "absent.h5: no such file");
  {
    std::ofstream text(dir.File("bed.h5"));
    text << "x,y,z\n1,2,3\n";
  }
  EXPECT_ERROR_HAS(H5File::OpenRead(dir.File("bed.h5")), "bed.h5: not an HDF5 file or truncated");
  EXPECT_ERROR_HAS(H5File::OpenRead(dir.path().string()), "not a regular file");

  const std::string path = dir.File("cut.h5");
  {
    H5File f = H5File::Create(path);
    std::vector<double> big(50000, 1.25);
    f.WriteMatrix("particles/position", big, big.size() / 2, 2);
    f.SetAttribute("seed", std::int64_t{1});
    f.Close();
  }
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  EXPECT_ERROR_HAS(H5File::OpenRead(path), "cut.h5: not an HDF5 file or truncated");
  EXPECT_ERROR_HAS(H5File::OpenReadWrite(path), "cut.h5: not an HDF5 file or truncated");
  std::filesystem::resize_file(path, 0);
  EXPECT_ERROR_HAS(H5File::OpenRead(path), "cut.h5: not an HDF5 file or truncated");
}

TEST(H5, ReadOnlyFileRejectsWritesWithAnError) {
  TempDir dir;
  const std::string path = dir.File("ro.h5");
  H5File::Create(path).Close();
  H5File f = H5File::OpenRead(path);
  EXPECT_ERROR_HAS(f.WriteVector("x", std::vector<double>{1}), "ro.h5: /x: cannot create dataset");
  EXPECT_ERROR_HAS(f.CreateGroup("g"), "ro.h5: /g: cannot create group");
  EXPECT_ERROR_HAS(f.SetAttribute("a", 1.0), "ro.h5: / attribute 'a': cannot create");
}

TEST(H5, CloseRefusesWhileObjectsAreOpen) {
  TempDir dir;
  H5File f = H5File::Create(dir.File("open.h5"));
  {
    Group g = f.CreateGroup("g");
    EXPECT_ERROR_HAS(f.Close(), "1 object(s) of this file are still open");
  }
  EXPECT_NO_THROW(f.Close());
  EXPECT_NO_THROW(f.Close());  // closing twice is harmless
}

TEST(H5, SeriesAppendsAndReopensAfterRestart) {
  TempDir dir;
  const std::string path = dir.File("series.h5");
  {
    H5File f = H5File::Create(path);
    auto time = Series<double>::Create(f, "sensors/time");
    auto force = Series<double>::Create(f, "sensors/roller/force", {3}, {.gzip_level = 4});
    auto contacts = Series<std::int32_t>::Create(f, "sensors/contacts", {}, {.chunk_rows = 7});
    for (int i = 0; i < 100; ++i) {
      time.Append(i * 0.01);
      const double row[3] = {1.0 * i, 2.0 * i, -1.0 * i};
      force.AppendRow(row);
      contacts.Append(i);
    }
    EXPECT_EQ(force.Rows(), 100u);
    EXPECT_EQ(force.RowSize(), 3u);
    EXPECT_ERROR_HAS(force.Append(1.0), "Append(value) is for scalar series");
    const double short_row[2] = {0, 0};
    EXPECT_ERROR_HAS(force.AppendRow(short_row), "row of 2 values, expected 3");
    const double ragged[4] = {0, 0, 0, 0};
    EXPECT_ERROR_HAS(force.AppendRows(ragged), "not a whole number of rows of 3");
    EXPECT_ERROR_HAS(Series<double>::Create(f, "sensors/time"), "already exists");
    EXPECT_ERROR_HAS(Series<double>::Create(f, "bad", {0}), "is empty");
  }
  {
    H5File f = H5File::OpenReadWrite(path);
    auto time = Series<double>::Open(f, "sensors/time");
    auto force = Series<double>::Open(f, "/sensors/roller/force");
    EXPECT_EQ(time.Rows(), 100u);
    EXPECT_EQ(force.RowShape(), std::vector<std::size_t>{3});
    // A restart from a checkpoint at row 60 drops the rows written after it.
    time.Resize(60);
    force.Resize(60);
    std::vector<double> rows;
    for (int i = 60; i < 80; ++i) {
      time.Append(i * 0.01);
      rows.insert(rows.end(), {1.0 * i, 2.0 * i, -1.0 * i});
    }
    force.AppendRows(rows);
    EXPECT_ERROR_HAS(Series<std::int64_t>::Open(f, "sensors/time"), "stored as floating-point");
    f.WriteVector("fixed", std::vector<double>{1, 2});
    EXPECT_ERROR_HAS(Series<double>::Open(f, "fixed"), "/fixed: is not an extendible series");
  }
  H5File f = H5File::OpenRead(path);
  const auto time = Series<double>::Open(f, "sensors/time");
  ASSERT_EQ(time.Rows(), 80u);
  const auto t = time.ReadAll();
  for (int i = 0; i < 80; ++i) EXPECT_EQ(t[static_cast<std::size_t>(i)], i * 0.01);
  const Matrix<double> force = f.ReadMatrix<double>("sensors/roller/force", 3, 80);
  EXPECT_EQ(force(79, 0), 79.0);
  EXPECT_EQ(force(61, 2), -61.0);
  const auto slice = Series<double>::Open(f, "sensors/roller/force").ReadRows(10, 2);
  EXPECT_EQ(slice, (std::vector<double>{10, 20, -10, 11, 22, -11}));
  EXPECT_EQ(f.ReadVector<std::int32_t>("sensors/contacts").back(), 99);
  EXPECT_ERROR_HAS(time.ReadRows(79, 2), "rows 79..81 requested, the series has 80");
}

TEST(H5, AtomicWriteReplacesOnlyOnSuccess) {
  TempDir dir;
  const std::string path = dir.File("checkpoint.h5");
  WriteH5Atomically(path, [](H5File& f) { f.WriteScalar("step", std::int64_t{100}); });
  EXPECT_EQ(H5File::OpenRead(path).ReadScalar<std::int64_t>("step"), 100);

  // A write that fails half way leaves the earlier checkpoint intact and no temporary behind.
  EXPECT_ERROR_HAS(WriteH5Atomically(path,
                                     [](H5File& f) {
                                       f.WriteScalar("step", std::int64_t{200});
                                       Fail("simulated failure while writing");
                                     }),
                   "simulated failure");
  EXPECT_EQ(H5File::OpenRead(path).ReadScalar<std::int64_t>("step"), 100);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string(), "checkpoint.h5");
  }
  // Errors inside the callback name the target file, not the temporary.
  EXPECT_ERROR_HAS(WriteH5Atomically(path, [](H5File& f) { f.OpenDataset("x"); }),
                   "checkpoint.h5: /x: dataset not found");

  WriteH5Atomically(path, [](H5File& f) { f.WriteScalar("step", std::int64_t{300}); });
  EXPECT_EQ(H5File::OpenRead(path).ReadScalar<std::int64_t>("step"), 300);
  EXPECT_ERROR_HAS(WriteH5Atomically(dir.File("no/such/dir/c.h5"), [](H5File&) {}),
                   "does not exist");
}

}  // namespace
}  // namespace seedbed::io
