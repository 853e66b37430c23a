#include "device/program.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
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

// A cached binary is stored behind a header that lets a damaged file be told from a good one: a
// cut copy or a full disk left files that made PoCL abort on every later render.
//   "RFKC1\n" | binary size (8 bytes, little endian) | FNV-1a of the binary (8 bytes) | binary
static const char kCacheMagic[6] = {'R', 'F', 'K', 'C', '1', '\n'};
constexpr size_t kCacheHeader = sizeof(kCacheMagic) + 16;

static uint64_t fnv1a_bytes(const std::vector<unsigned char>& b, size_t from) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = from; i < b.size(); ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

static uint64_t get_u64(const std::vector<unsigned char>& b, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b[at + static_cast<size_t>(i)];
  return v;
}

// The binary of a cache file, or an empty vector when the file is missing, not a regular
// file, or fails its size or checksum.
static std::vector<unsigned char> read_cached_binary(const std::string& path) {
  struct stat sb;
  if (stat(path.c_str(), &sb) != 0 || !S_ISREG(sb.st_mode)) return {};
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> f((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) return {};
  if (f.size() <= kCacheHeader || !std::equal(kCacheMagic, kCacheMagic + sizeof(kCacheMagic), f.begin()) ||
      get_u64(f, sizeof(kCacheMagic)) != f.size() - kCacheHeader ||
      get_u64(f, sizeof(kCacheMagic) + 8) != fnv1a_bytes(f, kCacheHeader))
    return {};
  return std::vector<unsigned char>(f.begin() + kCacheHeader, f.end());
}

// Writes the binary with its header to a temporary file, flushed to disk, renamed onto `path`;
// any failure leaves the cache without the entry (the next render builds it again).
static void write_cached_binary(const std::string& path, const std::vector<unsigned char>& bin) {
  std::vector<unsigned char> f(kCacheMagic, kCacheMagic + sizeof(kCacheMagic));
  const uint64_t fields[2] = {bin.size(), fnv1a_bytes(bin, 0)};
  for (uint64_t v : fields)
    for (int i = 0; i < 8; ++i) f.push_back(static_cast<unsigned char>(v >> (8 * i)));
  f.insert(f.end(), bin.begin(), bin.end());
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!out) return;
  bool ok = std::fwrite(f.data(), 1, f.size(), out) == f.size() && std::fflush(out) == 0 && fsync(fileno(out)) == 0;
  ok = std::fclose(out) == 0 && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) std::remove(tmp.c_str());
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
    const std::vector<unsigned char> bin = read_cached_binary(path);
    if (!bin.empty()) {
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
      // A binary the implementation refuses: fall through and rebuild from source.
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
        write_cached_binary(path, bin);
      }
    }
  }
  if (stats) {
    stats->from_cache = false;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return p;
}

void enqueue_items(cl_command_queue q, cl_kernel k, size_t n, cl_event* done) {
  size_t allowed = 0;
  RF_CL_CHECK(clGetKernelWorkGroupInfo(k, nullptr, CL_KERNEL_WORK_GROUP_SIZE, sizeof(allowed), &allowed, nullptr));
  size_t group = 1;
  while (group * 2 <= std::min(kGroupItems, allowed)) group *= 2;
  const size_t global = (n + group - 1) / group * group;
  RF_CL_CHECK(clEnqueueNDRangeKernel(q, k, 1, nullptr, &global, &group, 0, nullptr, done));
}

Kernel create_kernel(cl_program p, const char* name) {
  cl_int err = CL_SUCCESS;
  Kernel k(clCreateKernel(p, name, &err));
  if (err != CL_SUCCESS) throw DeviceError(std::string("clCreateKernel(") + name + ") failed: " + cl_error_name(err));
  return k;
}

}  // namespace rf
