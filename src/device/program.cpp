#include "device/program.h"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace rf {

static const EmbeddedSource* find_source(const std::string& name) {
  for (size_t i = 0; i < k_num_embedded_sources; ++i)
    if (name == k_embedded_sources[i].name) return &k_embedded_sources[i];
  return nullptr;
}

static void flatten_into(const std::string& name, std::set<std::string>& seen, std::string& out) {
  if (!seen.insert(name).second) return;
  const EmbeddedSource* src = find_source(name);
  if (!src) throw DeviceError("kernel source '" + name + "' is not embedded in this build");
  std::istringstream in(src->text);
  std::string line;
  while (std::getline(in, line)) {
    size_t p = line.find_first_not_of(" \t");
    if (p != std::string::npos && line.compare(p, 8, "#include") == 0) {
      size_t q0 = line.find('"', p);
      size_t q1 = q0 == std::string::npos ? q0 : line.find('"', q0 + 1);
      if (q1 != std::string::npos) {
        flatten_into(line.substr(q0 + 1, q1 - q0 - 1), seen, out);
        continue;
      }
    }
    out += line;
    out += '\n';
  }
}

std::string flatten_source(const std::string& name) {
  std::set<std::string> seen;
  std::string out;
  flatten_into(name, seen, out);
  return out;
}

// FNV-1a, 64 bits: a cache key, not a security hash.
static uint64_t fnv1a(const std::string& s, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

static std::string cache_dir() {
  if (const char* d = std::getenv("RAYFILM_CACHE_DIR")) return std::string(d) == "off" ? "" : d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/rayfilm";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/rayfilm";
  return "";
}

static void make_dirs(const std::string& path) {
  for (size_t i = 1; i <= path.size(); ++i)
    if (i == path.size() || path[i] == '/') mkdir(path.substr(0, i).c_str(), 0755);
}

static std::string build_log(cl_program p, cl_device_id d) {
  size_t n = 0;
  clGetProgramBuildInfo(p, d, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n);
  std::string log(n, '\0');
  clGetProgramBuildInfo(p, d, CL_PROGRAM_BUILD_LOG, n, log.data(), nullptr);
  return log;
}

Program build_program(const DeviceContext& ctx, const std::string& name, const std::string& options,
                      ProgramStats* stats) {
  auto t0 = std::chrono::steady_clock::now();
  const std::string source = flatten_source(name);
  const std::string opts = "-cl-std=CL1.2 " + options;
  const DeviceInfo& di = ctx.info();
  uint64_t key = fnv1a(source);
  key = fnv1a(opts, key);
  key = fnv1a(di.platform_name + "|" + di.name + "|" + di.version + "|" + di.driver, key);
  char keyhex[17];
  std::snprintf(keyhex, sizeof keyhex, "%016llx", static_cast<unsigned long long>(key));
  const std::string dir = cache_dir();
  const std::string path = dir.empty() ? "" : dir + "/" + name + "-" + keyhex + ".bin";
  cl_device_id dev = di.id;
  cl_int err = CL_SUCCESS;

  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::vector<unsigned char> bin((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const unsigned char* ptr = bin.data();
      size_t len = bin.size();
      cl_int status = CL_SUCCESS;
      Program p(clCreateProgramWithBinary(ctx.context(), 1, &dev, &len, &ptr, &status, &err));
      if (err == CL_SUCCESS && status == CL_SUCCESS &&
          clBuildProgram(p.get(), 1, &dev, opts.c_str(), nullptr, nullptr) == CL_SUCCESS) {
        if (stats) {
          stats->from_cache = true;
          stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        return p;
      }
      // A stale or foreign binary: fall through and rebuild from source.
    }
  }

  const char* src = source.c_str();
  size_t len = source.size();
  Program p(clCreateProgramWithSource(ctx.context(), 1, &src, &len, &err));
  RF_CL_CHECK_ERR(err, "clCreateProgramWithSource");
  err = clBuildProgram(p.get(), 1, &dev, opts.c_str(), nullptr, nullptr);
  if (err != CL_SUCCESS)
    throw DeviceError("building kernel program '" + name + "' failed (" + cl_error_name(err) + "):\n" +
                      build_log(p.get(), dev));
  if (!path.empty()) {
    size_t bin_size = 0;
    if (clGetProgramInfo(p.get(), CL_PROGRAM_BINARY_SIZES, sizeof(bin_size), &bin_size, nullptr) == CL_SUCCESS &&
        bin_size > 0) {
      std::vector<unsigned char> bin(bin_size);
      unsigned char* ptr = bin.data();
      if (clGetProgramInfo(p.get(), CL_PROGRAM_BINARIES, sizeof(ptr), &ptr, nullptr) == CL_SUCCESS) {
        make_dirs(dir);
        const std::string tmp = path + ".tmp" + std::to_string(::getpid());
        std::ofstream out(tmp, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
        out.close();
        if (out)
          std::rename(tmp.c_str(), path.c_str());
        else
          std::remove(tmp.c_str());
      }
    }
  }
  if (stats) {
    stats->from_cache = false;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return p;
}

Kernel create_kernel(cl_program p, const char* name) {
  cl_int err = CL_SUCCESS;
  Kernel k(clCreateKernel(p, name, &err));
  if (err != CL_SUCCESS) throw DeviceError(std::string("clCreateKernel(") + name + ") failed: " + cl_error_name(err));
  return k;
}

}  // namespace rf
