#pragma once
// Editing checkpoint files in tests, as an older or damaged file would be.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace talus::test {

template <class F>
void edit_file(const std::string& file, F f) {
  hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(h >= 0);
  f(h);
  H5Fclose(h);
}

// Replaces the dataset at `path` by a one-dimensional one of unsigned integers (bytes or
// 64-bit).
template <class T>
void replace_column(hid_t f, const char* path, const std::vector<T>& v) {
  static_assert(std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint64_t>);
  const hid_t type = std::is_same_v<T, std::uint8_t> ? H5T_NATIVE_UINT8 : H5T_NATIVE_UINT64;
  REQUIRE(H5Ldelete(f, path, H5P_DEFAULT) >= 0);
  const hsize_t n = v.size();
  hid_t sp = H5Screate_simple(1, &n, nullptr);
  hid_t d = H5Dcreate2(f, path, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(d >= 0);
  REQUIRE(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  H5Dclose(d);
  H5Sclose(sp);
}

// Replaces the dataset at `path` by a one-dimensional one of variable-length strings.
inline void replace_strings(hid_t f, const char* path, const std::vector<std::string>& v) {
  REQUIRE(H5Ldelete(f, path, H5P_DEFAULT) >= 0);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  const hsize_t n = v.size();
  hid_t sp = H5Screate_simple(1, &n, nullptr);
  hid_t d = H5Dcreate2(f, path, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(d >= 0);
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  REQUIRE(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) >= 0);
  H5Dclose(d);
  H5Sclose(sp);
  H5Tclose(t);
}

}  // namespace talus::test
