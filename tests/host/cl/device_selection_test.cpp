#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <string>

#include "host/cl/device_selection.hpp"
#include "host/core/error.hpp"

using namespace patchseg::cl;

TEST_CASE("list_devices numbers every device with its properties", "[cl]") {
  const auto devices = list_devices();
  REQUIRE_FALSE(devices.empty());
  for (std::size_t i = 0; i < devices.size(); ++i) {
    CHECK(devices[i].index == static_cast<int>(i));
    CHECK_FALSE(devices[i].name.empty());
    CHECK_FALSE(devices[i].platform_name.empty());
    CHECK(devices[i].compute_units > 0u);
    CHECK(devices[i].global_mem_bytes > 0u);
    CHECK(devices[i].max_alloc_bytes > 0u);
    CHECK(devices[i].max_alloc_bytes <= devices[i].global_mem_bytes);
    CHECK(devices[i].max_work_group_size > 0u);
  }
}

TEST_CASE("select_device: default prefers a GPU, else a CPU", "[cl]") {
  const auto devices = list_devices();
  const DeviceInfo chosen = select_device({});
  const bool any_gpu = std::any_of(devices.begin(), devices.end(), [](const DeviceInfo& d) { return d.type == "GPU"; });
  if (any_gpu) {
    CHECK(chosen.type == "GPU");
  } else {
    const bool any_cpu =
        std::any_of(devices.begin(), devices.end(), [](const DeviceInfo& d) { return d.type == "CPU"; });
    if (any_cpu) CHECK(chosen.type == "CPU");
  }
  // The first device of the preferred type.
  for (const auto& d : devices) {
    if (d.type == chosen.type) {
      CHECK(d.index == chosen.index);
      break;
    }
  }
}

TEST_CASE("select_device by index and by case-insensitive name substring", "[cl]") {
  const auto devices = list_devices();
  const DeviceInfo last = select_device({.spec = std::to_string(devices.size() - 1)});
  CHECK(last.index == static_cast<int>(devices.size()) - 1);

  std::string upper = devices[0].name.substr(0, std::min<std::size_t>(6, devices[0].name.size()));
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  const DeviceInfo by_name = select_device({.spec = upper});
  CHECK(by_name.index <= devices[0].index);  // the first device containing it
  const DeviceInfo by_platform = select_device({.spec = devices[0].platform_name});
  CHECK(by_platform.platform_name == devices[0].platform_name);
}

TEST_CASE("select_device fails clearly, listing the searched devices", "[cl]") {
  const auto devices = list_devices();
  try {
    select_device({.spec = "no such device anywhere"});
    FAIL("no exception");
  } catch (const patchseg::DeviceError& e) {
    const std::string what = e.what();
    CHECK(what.find("no such device anywhere") != std::string::npos);
    CHECK(what.find(devices[0].name) != std::string::npos);
  }
  CHECK_THROWS_AS(select_device({.spec = std::to_string(devices.size())}), patchseg::DeviceError);
}
