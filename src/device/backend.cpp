#include "device/backend.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "device/device.h"
#include "device/native_backend.h"
#include "device/opencl_backend.h"

namespace rf {

const char* film_mode_name(FilmMode m) {
  switch (m) {
    case FilmMode::Host:
      return "host";
    case FilmMode::Device:
      return "device";
    case FilmMode::Discard:
      return "discard";
  }
  return "?";
}

const char* transfer_mode_name(TransferMode m) {
  switch (m) {
    case TransferMode::Auto:
      return "auto";
    case TransferMode::Copy:
      return "copy";
    case TransferMode::Map:
      return "map";
  }
  return "?";
}

void DeviceStats::add_stage(const std::string& stage, double seconds) {
  auto it = std::find_if(stage_seconds.begin(), stage_seconds.end(), [&](const auto& kv) { return kv.first == stage; });
  if (it == stage_seconds.end())
    stage_seconds.emplace_back(stage, seconds);
  else
    it->second += seconds;
}

std::vector<DeviceDesc> list_all_devices() {
  std::vector<DeviceDesc> out;
  out.push_back(describe_native_device());
  try {
    for (const DeviceInfo& d : list_devices()) out.push_back(describe_opencl_device(d));
  } catch (const NoOpenCLError&) {
    // no OpenCL platform: the native device alone
  }
  for (size_t i = 0; i < out.size(); ++i) out[i].index = static_cast<int>(i);
  return out;
}

static std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

DeviceDesc select_device_desc(const std::vector<DeviceDesc>& devices, const std::string& spec, const std::string& flag) {
  if (spec.empty()) {
    for (const auto& d : devices)
      if (d.is_gpu) return d;
    for (const auto& d : devices)
      if (d.kind == "native") return d;
    return devices.front();
  }
  const std::string s = lower(spec);
  if (s == "cpu" || s == "native")
    for (const auto& d : devices)
      if (d.kind == "native") return d;
  if (std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); })) {
    size_t i = spec.size() > 6 ? devices.size() : std::stoul(spec);
    if (i < devices.size()) return devices[i];
    throw std::invalid_argument(flag + " " + spec + ": no device with that index (" + std::to_string(devices.size()) +
                                " found; see `rayfilm devices`)");
  }
  for (const auto& d : devices)
    if (lower(d.name).find(s) != std::string::npos || lower(d.platform).find(s) != std::string::npos) return d;
  throw std::invalid_argument(flag + " " + spec + ": no device name matches (see `rayfilm devices`)");
}

std::vector<DeviceDesc> select_device_descs(const std::vector<DeviceDesc>& devices, const std::string& spec,
                                            const std::string& flag) {
  if (lower(spec) == "all") {
    // the CPU once: an OpenCL CPU device beside the native one would share its cores
    const bool native = std::any_of(devices.begin(), devices.end(), [](const DeviceDesc& d) { return d.kind == "native"; });
    std::vector<DeviceDesc> out;
    for (const DeviceDesc& d : devices)
      if (!(native && d.kind == "opencl" && d.type == "CPU")) out.push_back(d);
    return out;
  }
  if (spec.find(',') == std::string::npos) return {select_device_desc(devices, spec, flag)};
  std::vector<DeviceDesc> out;
  size_t at = 0;
  while (at <= spec.size()) {
    size_t comma = spec.find(',', at);
    if (comma == std::string::npos) comma = spec.size();
    std::string item = spec.substr(at, comma - at);  // spaces around an item ("0, cpu") are not its name
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    if (item.empty() || lower(item) == "all")
      throw std::invalid_argument(flag + " " + spec + ": expected a list of devices such as 0,cpu (or all)");
    out.push_back(select_device_desc(devices, item, flag));
    at = comma + 1;
  }
  return out;
}

std::unique_ptr<Backend> open_backend(const DeviceDesc& desc, int threads) {
  if (desc.kind == "native") {
    DeviceDesc d = describe_native_device(threads);
    d.index = desc.index;
    return make_native_backend(d, threads);
  }
  std::vector<DeviceInfo> cl = list_devices();
  if (desc.opencl_index < 0 || desc.opencl_index >= static_cast<int>(cl.size()))
    throw DeviceError("OpenCL device " + desc.name + " is gone");
  return make_opencl_backend(desc, cl[static_cast<size_t>(desc.opencl_index)]);
}

}  // namespace rf
