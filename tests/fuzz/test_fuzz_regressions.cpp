// One test per bug the fuzz targets and the sanitizer runs found (docs/reliability.md): the
// input that broke a reader is now refused with an InputError that says what is wrong. The
// inputs are in fuzz/corpus/<target>/ (the HDF5 ones are written here, as they are built).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <string>

#include "cases/case_checks.hpp"
#include "core/error.hpp"
#include "core/h5_file.hpp"
#include "coupling/fe2/fe2_checkpoint.hpp"
#include "dem/packing.hpp"
#include "fem/gmsh_reader.hpp"
#include "tests/support/scratch.hpp"

namespace fdem {
namespace {

const std::string kCorpus = std::string(FDEM_SOURCE_DIR) + "/fuzz/corpus/";

// The message of the InputError f throws ("" if it throws none).
template <typename F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FuzzRegressions, GmshCurveBlockOfPointElementsIsRefused) {
  // A curve (dim 1) block of 1-node point elements was read as 2-node edges: a read past
  // the element's node list.
  const auto m = input_error([] { fem::read_gmsh(kCorpus + "gmsh/curve_block_of_points.msh"); });
  EXPECT_NE(m.find("element block of dimension 1 holds Gmsh element type 15"), std::string::npos)
      << m;
}

TEST(FuzzRegressions, GmshNegativeOrHugeCountsAreRefused) {
  // Counts sized vectors before anything was read: std::length_error for -1, an allocation
  // of 8 PB for 1e15.
  auto m = input_error([] { fem::read_gmsh(kCorpus + "gmsh/negative_node_count.msh"); });
  EXPECT_NE(m.find(":6: malformed node block header: count -1"), std::string::npos) << m;
  m = input_error([] { fem::read_gmsh(kCorpus + "gmsh/huge_node_count.msh"); });
  EXPECT_NE(m.find("is more than the file can hold"), std::string::npos) << m;
  m = input_error([] { fem::read_gmsh(kCorpus + "gmsh/negative_physical_count.msh"); });
  EXPECT_NE(m.find("malformed entity line: count -5"), std::string::npos) << m;
}

TEST(FuzzRegressions, GmshReaderRefusesADevice) {
  const auto m = input_error([] { fem::read_gmsh("/dev/zero"); });
  EXPECT_NE(m.find("not a regular file"), std::string::npos) << m;
}

TEST(FuzzRegressions, CaseWithADeviceAsMeshFileIsCheckedAtOnce) {
  // The memory check read the declared counts of the mesh file line by line: /dev/zero
  // has no line end, so it read forever (growing one line).
  const auto t0 = std::chrono::steady_clock::now();
  const std::string path = kCorpus + "case/mesh_file_is_a_device.json";
  const auto root = core::load_json_file(path);
  input_error([&] { cases::check_fem_case(root, path); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

// A file with the attributes and datasets of an FE² checkpoint's header (1 Gauss point, 2
// dofs) and the given n_points.
void write_checkpoint_header(const std::string& path, double n_points) {
  core::H5File f(path, core::H5File::Mode::Create);
  for (const char* a : {"t", "next_dt", "step", "dt_prev"}) f.attribute("/checkpoint", a, 0.0);
  f.attribute("/checkpoint", "n_points", n_points);
  f.attribute("/checkpoint", "format_version", std::int64_t{1});
  const std::vector<double> two(2, 0.0);
  for (const char* d : {"/checkpoint/u", "/checkpoint/f_int", "/checkpoint/du_prev"})
    f.write(d, two, {2});
}

TEST(FuzzRegressions, CheckpointWithANegativePointCountIsRefused) {
  // n_points = -1 was converted to size_t (undefined behaviour; UBSan float-cast-overflow).
  const std::string p = test::scratch("negative_points.h5");
  for (const double n : {-1.0, 1e300, 0.5}) {
    write_checkpoint_header(p, n);
    const auto m = input_error([&] { fe2::check_checkpoint(p, 2, 1, "test"); });
    EXPECT_NE(m.find("/checkpoint@n_points = "), std::string::npos) << m;
    EXPECT_NE(m.find("is not a count"), std::string::npos) << m;
  }
}

TEST(FuzzRegressions, DatasetDeclaringMoreThanItsFileHoldsIsRefused) {
  // A chunked dataset of 1e12 doubles that was never written takes a few bytes of file:
  // reading it allocated 8 TB.
  const std::string p = test::scratch("huge_extent.h5");
  {
    const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[1] = {1000000000000ull}, chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, chunk);
    const hid_t ds =
        H5Dcreate2(f, "/big", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  const core::H5File f(p, core::H5File::Mode::Read);
  const auto m = input_error([&] { f.read_doubles("/big"); });
  EXPECT_NE(m.find("dataset /big declares more values than the file can hold"), std::string::npos)
      << m;
}

TEST(FuzzRegressions, DatasetOfAHugeElementTypeIsRefused) {
  // The fuzz run's packing whose /packing/history_ut stores numbers of 2147483656 bytes:
  // HDF5 sized its conversion buffers by them (a 2 GB allocation, cleared: out of memory, or
  // a hang past the fuzzer's time limit).
  const auto m =
      input_error([] { dem::load_packing(kCorpus + "packing/hdf5_huge_element_type.h5"); });
  EXPECT_NE(m.find("stores elements of 2147483656 bytes"), std::string::npos) << m;
}

TEST(FuzzRegressions, DatasetDeclaringHugeChunksIsRefused) {
  // Ten doubles in chunks of 2.5e8 doubles (2 GB): HDF5 allocates a whole chunk to read
  // the ten (written by hand beside the finding above, which was a huge element type).
  const std::string p = test::scratch("huge_chunks.h5");
  {
    const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[1] = {10}, max_dims[1] = {H5S_UNLIMITED}, chunk[1] = {250000000ull};
    const hid_t space = H5Screate_simple(1, dims, max_dims);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, chunk);
    const hid_t ds =
        H5Dcreate2(f, "/chunked", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    EXPECT_GE(ds, 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  const core::H5File f(p, core::H5File::Mode::Read);
  const auto m = input_error([&] { f.read_doubles("/chunked"); });
  EXPECT_NE(m.find("dataset /chunked declares more values than the file can hold"),
            std::string::npos)
      << m;
}

}  // namespace
}  // namespace fdem
