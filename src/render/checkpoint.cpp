#include "render/checkpoint.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "render/integrator.h"
#include "shared/rf_mlt.h"
#include "shared/rf_record.h"
#include "util/paths.h"

namespace rf {
namespace {

// The layout (docs/checkpoints.md):
//   "RFCHKPT\n" | header bytes H (u64) | H bytes of "key value" lines |
//   the film: W x H pixels of float32 R, G, B, row-major |
//   chains only: RfChainParams, then the ChainSnapshot arrays in their order |
//   trailer: bytes before the trailer (u64), CRC-32 of bytes [8, that) (u32), "END\n".
// Numbers little-endian (the machines rayfilm runs on); floats in the header as C99 hex
// floats, exact.
constexpr char kMagic[8] = {'R', 'F', 'C', 'H', 'K', 'P', 'T', '\n'};
constexpr char kEnd[4] = {'E', 'N', 'D', '\n'};
constexpr size_t kTrailerBytes = 8 + 4 + 4;
constexpr uint64_t kMaxHeaderBytes = uint64_t{1} << 20;
// Rows read or written at once: about 16 MiB of a wide film, at least one row.
constexpr size_t kChunkBytes = size_t{16} << 20;

// Values on one line: '%', newlines and other control bytes as %XX.
std::string escape(const std::string& v) {
  std::string o;
  for (unsigned char c : v) {
    if (c == '%' || c < 0x20 || c == 0x7f) {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  return o;
}

bool unescape(const std::string& v, std::string& o) {
  o.clear();
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] != '%') {
      o += v[i];
      continue;
    }
    if (i + 2 >= v.size() || !std::isxdigit(static_cast<unsigned char>(v[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(v[i + 2])))
      return false;
    o += static_cast<char>(std::stoi(v.substr(i + 1, 2), nullptr, 16));
    i += 2;
  }
  return true;
}

std::string hexfloat(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

// The writer: the temporary file, its running CRC.
class Out {
 public:
  Out(const std::string& path, const std::string& tmp) : m_path(path), m_tmp(tmp) {
    m_fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (m_fd < 0) fail("cannot create it");
  }
  ~Out() {
    if (m_fd >= 0) close(m_fd);
    if (!m_done) unlink(m_tmp.c_str());
  }
  void put(const void* p, size_t n, bool crc = true) {
    if (crc) m_crc = crc32_z(m_crc, static_cast<const Bytef*>(p), n);
    const char* c = static_cast<const char*>(p);
    while (n > 0) {
      const ssize_t w = write(m_fd, c, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) fail("writing failed");
      c += w, n -= static_cast<size_t>(w), m_bytes += static_cast<uint64_t>(w);
    }
  }
  void put_u64(uint64_t v) { put(&v, sizeof v); }
  uint64_t bytes() const { return m_bytes; }
  uint32_t crc() const { return static_cast<uint32_t>(m_crc); }
  // fsync, rename onto the target, fsync its directory: the checkpoint is then the new one.
  void commit() {
    if (fsync(m_fd) != 0) fail("fsync failed");
    if (close(m_fd) != 0) {
      m_fd = -1;
      fail("closing failed");
    }
    m_fd = -1;
    if (std::rename(m_tmp.c_str(), m_path.c_str()) != 0) fail("could not move it into place");
    m_done = true;
    const int dfd = open(directory_of(m_path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      fsync(dfd);
      close(dfd);
    }
  }

 private:
  [[noreturn]] void fail(const char* what) {
    const int err = errno;
    throw std::runtime_error("checkpoint " + m_path + ": " + what +
                             (err ? std::string(": ") + std::strerror(err) : ""));
  }
  std::string m_path, m_tmp;
  int m_fd = -1;
  bool m_done = false;
  uLong m_crc = crc32_z(0L, Z_NULL, 0);
  uint64_t m_bytes = 0;
};

// The reader: exact reads, the running CRC, one-line errors naming the file.
class In {
 public:
  explicit In(const std::string& path) : m_path(path) {
    struct stat sb;
    if (stat(path.c_str(), &sb) != 0) bad("does not exist");
    if (S_ISDIR(sb.st_mode)) bad("is a directory");
    if (!S_ISREG(sb.st_mode)) bad("is not a regular file");
    m_size = static_cast<uint64_t>(sb.st_size);
    m_fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (m_fd < 0) bad(std::string("cannot be read: ") + std::strerror(errno));
  }
  ~In() {
    if (m_fd >= 0) close(m_fd);
  }
  [[noreturn]] void bad(const std::string& why) const {
    throw std::invalid_argument("checkpoint " + m_path + ": " + why);
  }
  void get(void* p, size_t n, bool crc = true) {
    char* c = static_cast<char*>(p);
    size_t left = n;
    while (left > 0) {
      const ssize_t r = read(m_fd, c, left);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) bad(std::string("reading failed: ") + std::strerror(errno));
      if (r == 0) bad("is truncated");
      c += r, left -= static_cast<size_t>(r);
    }
    if (crc) m_crc = crc32_z(m_crc, static_cast<const Bytef*>(p), n);
    m_pos += n;
  }
  uint64_t get_u64() {
    uint64_t v;
    get(&v, sizeof v);
    return v;
  }
  uint64_t size() const { return m_size; }
  uint64_t pos() const { return m_pos; }
  uint32_t crc() const { return static_cast<uint32_t>(m_crc); }

 private:
  std::string m_path;
  int m_fd = -1;
  uint64_t m_size = 0, m_pos = 0;
  uLong m_crc = crc32_z(0L, Z_NULL, 0);
};

size_t rows_per_chunk(int width) {
  return std::max<size_t>(1, kChunkBytes / (static_cast<size_t>(width) * sizeof(float4)));
}

// Bytes of the chain section for a state of these sizes.
uint64_t chain_section_bytes(uint64_t chains, uint64_t dims, uint64_t records) {
  return sizeof(RfChainParams) + chain_snapshot_bytes(chains, dims, records);
}

char g_partial[4096];
std::atomic<bool> g_partial_set{false};

// The file a checkpoint is written to before it is renamed onto `path` (util/paths.h).
std::string temporary_for(const std::string& path) { return rf::temporary_for(path, "checkpoint", "tmp"); }

// What the chains' state must be to be one the kernels left (rf_mlt.h): its sizes the
// header's, primary samples in [0, 1], contributions and records finite and not negative, path
// lengths within a chain's depth, acceptances at most the proposals. "" when it is.
std::string chain_state_problem(const ResumeState& rs, uint64_t dims, uint64_t records) {
  const RfChainParams& p = rs.params;
  const ChainSnapshot& cs = rs.chain_state;
  if (p.chains != rs.chains || p.dims != dims || p.records != records) return "its chain parameters' sizes";
  if (!std::isfinite(p.b) || p.b < 0 || !(p.large_step >= 0 && p.large_step <= 1)) return "its chain parameters";
  for (int k = 0; k < 33; ++k)
    if (!std::isfinite(p.scale[k]) || p.scale[k] < 0 || !std::isfinite(p.large_density[k]) || p.large_density[k] < 0)
      return "its chain parameters";
  for (float u : cs.samples)
    if (!(u >= 0.0f && u <= 1.0f)) return "a chain's primary sample is outside [0, 1]";
  for (float v : cs.values)
    if (!std::isfinite(v) || v < 0) return "a chain's contribution is negative or not finite";
  for (const float4& r : cs.records)
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) || r.x < 0 || r.y < 0 || r.z < 0)
      return "a chain's record is negative or not finite";
  for (int32_t d : cs.depths)
    if (d < 0 || d > RF_MLT_MAX_DEPTH) return "a chain's path length";
  for (size_t c = 0; c + 3 < cs.counters.size(); c += 4)
    if (cs.counters[c + 1] > cs.counters[c] || cs.counters[c + 3] > cs.counters[c + 2]) return "a chain's counters";
  return "";
}

}  // namespace

void check_checkpoint_path(const std::string& path, const std::string& flag) {
  remove_stale_temporaries(directory_of(path), "checkpoint");  // of renders killed while they wrote
  check_destination(path, flag, temporary_for(path));
}

const char* partial_checkpoint_in_progress() { return g_partial_set.load() ? g_partial : nullptr; }

void write_checkpoint(const std::string& path, const Checkpoint& ck, const Film& film) {
  if (film.width() != ck.width || film.height() != ck.height)
    throw std::logic_error("write_checkpoint: the film's size is not the checkpoint's");
  const ResumeState& rs = ck.state;
  std::string h;
  auto line = [&h](const std::string& k, const std::string& v) { h += k + " " + escape(v) + "\n"; };
  line("version", std::to_string(kCheckpointVersion));
  line("width", std::to_string(ck.width));
  line("height", std::to_string(ck.height));
  line("samples", std::to_string(ck.samples));
  line("done", std::to_string(rs.done));
  line("batch", std::to_string(rs.batch));
  line("paths_camera", std::to_string(ck.paths[0]));
  line("paths_light", std::to_string(ck.paths[1]));
  for (const auto& [k, v] : ck.identity) line("id." + k, v);
  for (const std::string& a : ck.args) line("arg", a);
  const ChainSnapshot& cs = rs.chain_state;
  if (rs.chains > 0) {
    line("chains", std::to_string(rs.chains));
    line("chain_dims", std::to_string(cs.samples.size() / rs.chains));
    line("chain_records", std::to_string(cs.records.size() / rs.chains));
    line("steps", std::to_string(rs.steps));
    line("steps_per_pass", std::to_string(rs.steps_per_pass));
    line("bootstrap", std::to_string(rs.stats.bootstrap));
    line("bootstrap_b", hexfloat(rs.stats.b));
    line("bootstrap_stderr", hexfloat(rs.stats.b_stderr));
    line("bootstrap_seconds", hexfloat(rs.stats.bootstrap_seconds));
  }

  const std::string tmp = temporary_for(path);
  if (tmp.size() < sizeof g_partial) {
    std::memcpy(g_partial, tmp.c_str(), tmp.size() + 1);
    g_partial_set.store(true);
  }
  struct Unregister {
    ~Unregister() { g_partial_set.store(false); }
  } unregister;
  Out out(path, tmp);
  out.put(kMagic, sizeof kMagic, false);
  out.put_u64(h.size());
  out.put(h.data(), h.size());
  const size_t rows = rows_per_chunk(ck.width);
  std::vector<float4> sums(rows * static_cast<size_t>(ck.width));
  std::vector<float> rgb(sums.size() * 3);
  for (int y0 = 0; y0 < ck.height; y0 += static_cast<int>(rows)) {
    const int y1 = std::min(ck.height, y0 + static_cast<int>(rows));
    film.read_rows(y0, y1, sums.data());
    const size_t n = static_cast<size_t>(y1 - y0) * ck.width;
    for (size_t i = 0; i < n; ++i) rgb[3 * i] = sums[i].x, rgb[3 * i + 1] = sums[i].y, rgb[3 * i + 2] = sums[i].z;
    out.put(rgb.data(), n * 3 * sizeof(float));
  }
  if (rs.chains > 0) {
    out.put(&rs.params, sizeof rs.params);
    out.put(cs.samples.data(), cs.samples.size() * sizeof(float));
    out.put(cs.records.data(), cs.records.size() * sizeof(float4));
    out.put(cs.values.data(), cs.values.size() * sizeof(float));
    out.put(cs.depths.data(), cs.depths.size() * sizeof(int32_t));
    out.put(cs.counters.data(), cs.counters.size() * sizeof(uint32_t));
  }
  const uint64_t end = out.bytes();
  const uint32_t crc = out.crc();
  out.put(&end, sizeof end, false);
  out.put(&crc, sizeof crc, false);
  out.put(kEnd, sizeof kEnd, false);
  out.commit();
}

Checkpoint read_checkpoint(const std::string& path, Film* film) {
  In in(path);
  if (in.size() < sizeof kMagic + 8 + kTrailerBytes) in.bad("is too short to be a checkpoint");
  char magic[sizeof kMagic];
  in.get(magic, sizeof magic, false);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) in.bad("is not a rayfilm checkpoint");
  const uint64_t hbytes = in.get_u64();
  if (hbytes > kMaxHeaderBytes || hbytes > in.size()) in.bad("is damaged (its header size is not possible)");
  std::string h(hbytes, '\0');
  in.get(h.data(), h.size());

  Checkpoint ck;
  std::map<std::string, std::string> f;
  for (size_t at = 0; at < h.size();) {
    const size_t nl = h.find('\n', at);
    if (nl == std::string::npos) in.bad("is damaged (its header's last line is cut)");
    const std::string l = h.substr(at, nl - at);
    at = nl + 1;
    const size_t sp = l.find(' ');
    std::string key = l.substr(0, sp), value;
    if (sp == std::string::npos || !unescape(l.substr(sp + 1), value)) in.bad("is damaged (header line '" + l + "')");
    if (key == "arg")
      ck.args.push_back(value);
    else if (key.rfind("id.", 0) == 0)
      ck.identity.emplace_back(key.substr(3), value);
    else
      f[key] = value;
  }
  auto num = [&](const char* k, uint64_t max) -> uint64_t {
    auto it = f.find(k);
    if (it == f.end()) in.bad(std::string("is damaged (no '") + k + "' in its header)");
    const std::string& v = it->second;
    errno = 0;
    char* end = nullptr;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || *end || errno == ERANGE || v[0] == '-' || x > max)
      in.bad(std::string("is damaged (") + k + " '" + v + "')");
    return x;
  };
  auto real = [&](const char* k) -> double {
    auto it = f.find(k);
    char* end = nullptr;
    const double x = it == f.end() ? NAN : std::strtod(it->second.c_str(), &end);
    if (it == f.end() || *end || !std::isfinite(x)) in.bad(std::string("is damaged (") + k + ")");
    return x;
  };
  const uint64_t version = num("version", UINT32_MAX);
  if (version != kCheckpointVersion)
    in.bad("was written by another version of rayfilm (checkpoint format " + std::to_string(version) +
           "; this one reads format " + std::to_string(kCheckpointVersion) + ")");
  ck.width = static_cast<int>(num("width", RF_MAX_IMAGE_DIM));
  ck.height = static_cast<int>(num("height", RF_MAX_IMAGE_DIM));
  if (ck.width < 1 || ck.height < 1) in.bad("is damaged (an image size of 0)");
  ck.samples = num("samples", UINT64_MAX);
  ResumeState& rs = ck.state;
  rs.done = num("done", UINT64_MAX);
  rs.batch = static_cast<uint32_t>(num("batch", UINT32_MAX));
  ck.paths[0] = num("paths_camera", UINT64_MAX);
  ck.paths[1] = num("paths_light", UINT64_MAX);
  uint64_t dims = 0, records = 0;
  if (f.count("chains")) {
    rs.chains = static_cast<uint32_t>(num("chains", 1u << 24));
    dims = num("chain_dims", 1u << 16);
    records = num("chain_records", 1u << 16);
    rs.steps = num("steps", UINT32_MAX);
    rs.steps_per_pass = static_cast<uint32_t>(num("steps_per_pass", UINT32_MAX));
    rs.stats.bootstrap = num("bootstrap", UINT64_MAX);
    rs.stats.b = real("bootstrap_b");
    rs.stats.b_stderr = real("bootstrap_stderr");
    rs.stats.bootstrap_seconds = real("bootstrap_seconds");
    if (rs.chains == 0 || rs.steps_per_pass == 0 || rs.done != rs.steps * rs.chains)
      in.bad("is damaged (its chains' steps do not add up)");
  }
  // What the header's counts must say of each other (a checksum catches accidents, not edits:
  // a count edited and the checksum recomputed resumed at the wrong brightness). The film's
  // path counts are the samples done, per estimator the integrator feeds; chains count their
  // mutations as camera paths (or none, when the bootstrap found no light).
  {
    std::string name;
    for (const auto& [k, v] : ck.identity)
      if (k == "integrator") name = v;
    const Integrator* integ = find_integrator(name);
    if (!integ) in.bad("is damaged (its integrator '" + name + "' is none of rayfilm's)");
    const bool chains = integ->chains();
    if (chains != (rs.chains > 0))
      in.bad(std::string("is damaged (") +
             (chains ? "a Markov-chain render without its chains" : "chains in a render of " + name) + ")");
    if (rs.done > ck.samples)
      in.bad("is damaged (" + std::to_string(rs.done) + " samples done of " + std::to_string(ck.samples) + ")");
    if (!chains && rs.batch == 0) in.bad("is damaged (a batch of 0 samples)");
    const uint64_t camera = rs.done * integ->paths_per_sample(Estimator::Camera);
    const uint64_t light = rs.done * integ->paths_per_sample(Estimator::Light);
    if ((ck.paths[0] != camera && !(chains && ck.paths[0] == 0)) || ck.paths[1] != light)
      in.bad("is damaged (its film counts " + std::to_string(ck.paths[0]) + " camera and " +
             std::to_string(ck.paths[1]) + " light paths for " + std::to_string(rs.done) + " samples of " + name + ")");
  }
  // The size the header promises, then the data, each byte in the checksum.
  const uint64_t pixels = static_cast<uint64_t>(ck.width) * static_cast<uint64_t>(ck.height);
  const uint64_t expected = sizeof kMagic + 8 + hbytes + pixels * 12 +
                            (rs.chains ? chain_section_bytes(rs.chains, dims, records) : 0) + kTrailerBytes;
  if (in.size() < expected)
    in.bad("is truncated (" + std::to_string(in.size()) + " of " + std::to_string(expected) + " bytes)");
  if (in.size() > expected)
    in.bad("is damaged (" + std::to_string(in.size() - expected) + " bytes more than its header says)");
  if (!film) return ck;
  if (film->width() != ck.width || film->height() != ck.height)
    throw std::logic_error("read_checkpoint: the film's size is not the checkpoint's");

  // The film: each pixel's saved sums added as one record (0 + s = s exactly, and the records
  // that follow add in the order an uninterrupted render adds them); zero pixels are skipped.
  const size_t rows = rows_per_chunk(ck.width);
  std::vector<float> rgb(rows * static_cast<size_t>(ck.width) * 3);
  std::vector<float4> recs;
  recs.reserve(rows * static_cast<size_t>(ck.width));
  bool finite = true, negative = false;
  for (int y0 = 0; y0 < ck.height; y0 += static_cast<int>(rows)) {
    const int y1 = std::min(ck.height, y0 + static_cast<int>(rows));
    const size_t n = static_cast<size_t>(y1 - y0) * ck.width;
    in.get(rgb.data(), n * 3 * sizeof(float));
    recs.clear();
    for (size_t i = 0; i < n; ++i) {
      const float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
      finite = finite && std::isfinite(r) && std::isfinite(g) && std::isfinite(b);
      negative = negative || r < 0 || g < 0 || b < 0;  // radiance times non-negative filter weights
      if (r == 0.0f && g == 0.0f && b == 0.0f && !std::signbit(r) && !std::signbit(g) && !std::signbit(b)) continue;
      const uint32_t x = static_cast<uint32_t>(i % ck.width), y = static_cast<uint32_t>(y0 + i / ck.width);
      recs.push_back(record_make(make_float3(r, g, b), x, y));
    }
    if (!recs.empty()) film->contribute(recs.data(), recs.size());
  }
  if (rs.chains > 0) {
    ChainSnapshot& cs = rs.chain_state;
    in.get(&rs.params, sizeof rs.params);
    cs.samples.resize(rs.chains * dims);
    cs.records.resize(rs.chains * records);
    cs.values.resize(rs.chains);
    cs.depths.resize(rs.chains);
    cs.counters.resize(4ull * rs.chains);
    in.get(cs.samples.data(), cs.samples.size() * sizeof(float));
    in.get(cs.records.data(), cs.records.size() * sizeof(float4));
    in.get(cs.values.data(), cs.values.size() * sizeof(float));
    in.get(cs.depths.data(), cs.depths.size() * sizeof(int32_t));
    in.get(cs.counters.data(), cs.counters.size() * sizeof(uint32_t));
  }
  const uint32_t crc = in.crc();
  const uint64_t end_expected = in.pos();
  uint64_t end = 0;
  uint32_t saved_crc = 0;
  char tail[sizeof kEnd];
  in.get(&end, sizeof end, false);
  in.get(&saved_crc, sizeof saved_crc, false);
  in.get(tail, sizeof tail, false);
  if (end != end_expected || std::memcmp(tail, kEnd, sizeof kEnd) != 0) in.bad("is damaged (its trailer)");
  if (saved_crc != crc) in.bad("is damaged (its checksum does not match its contents)");
  if (!finite) in.bad("is damaged (a pixel's sums are not finite)");
  if (negative) in.bad("is damaged (a pixel's sums are negative)");
  if (rs.chains > 0) {
    const std::string chain_problem = chain_state_problem(rs, dims, records);
    if (!chain_problem.empty()) in.bad("is damaged (" + chain_problem + ")");
  }
  film->add_paths(Estimator::Camera, ck.paths[0]);
  film->add_paths(Estimator::Light, ck.paths[1]);
  return ck;
}

std::string compare_identity(const std::vector<std::pair<std::string, std::string>>& saved,
                             const std::vector<std::pair<std::string, std::string>>& now, const std::string& first,
                             const std::string& second) {
  std::map<std::string, std::string> s(saved.begin(), saved.end());
  for (const auto& [k, v] : now) {
    auto it = s.find(k);
    const std::string was = it == s.end() ? "none" : it->second;
    if (was != v) return k + ": " + first + " has " + was + ", " + second + " " + v;
  }
  if (saved.size() != now.size()) return first + " describes its render by other settings than " + second;
  return "";
}

std::string scene_hash(const CompiledScene& cs, const RfCamera& camera) {
  // FNV-1a (64 bits) over each array's size and CRC-32 (zlib's, fast on a million triangles):
  // an identity check against a changed scene, not a defence against a forged one.
  uint64_t h = 1469598103934665603ull;
  auto bytes = [&h](const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  };
  auto array = [&](const auto& v) {
    const uint64_t n = v.size();
    const uint32_t crc = static_cast<uint32_t>(
        crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(v.data()), n * sizeof(v[0])));
    bytes(&n, sizeof n);
    bytes(&crc, sizeof crc);
  };
  array(cs.tris);
  array(cs.normals);
  array(cs.materials);
  array(cs.lights);
  array(cs.uvs);
  array(cs.textures);
  array(cs.data);
  bytes(&cs.env_light, sizeof cs.env_light);
  bytes(&cs.epsilon, sizeof cs.epsilon);
  bytes(&camera, sizeof camera);
  char out[20];
  std::snprintf(out, sizeof out, "%016" PRIx64, h);
  return out;
}

}  // namespace rf
