#include "io/packing_cache.hh"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <fmt/format.h>

#include "io/packing_file.hh"

namespace granflow {

namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'G', 'F', 'P', 'A', 'C', 'K', '\0', '\1'};
/// Bump when the generator changes what it makes: old cache files stop matching.
constexpr std::uint64_t kGeneratorVersion = 2;  // 2: rest tested from min(8 tau, settle_time / 2)

std::uint64_t fnv1a(const unsigned char* data, size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 0x100000001b3ULL;
  return h;
}

template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const auto* b = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), b, b + sizeof(T));
}

/// The request as bytes: what a cache entry must match exactly.
std::vector<unsigned char> key_bytes(const PackingRequest& q) {
  std::vector<unsigned char> k;
  put(k, kGeneratorVersion);
  for (double v : {q.width, q.depth, q.fill_height, q.diameter_min, q.diameter_max, q.friction, q.settle_time})
    put(k, v);
  put(k, q.seed);
  return k;
}

std::vector<unsigned char> encode(const PackingRequest& q, const Particles& p) {
  std::vector<unsigned char> out(kMagic, kMagic + sizeof kMagic);
  const auto key = key_bytes(q);
  out.insert(out.end(), key.begin(), key.end());
  put(out, static_cast<std::uint64_t>(p.size()));
  for (const auto* a : {&p.x, &p.y, &p.z, &p.diameter})
    for (double v : *a) put(out, v);
  for (std::int64_t v : p.id) put(out, v);
  put(out, fnv1a(out.data(), out.size()));
  return out;
}

/// The particles of a cache file's bytes, or false when they are not a valid
/// entry of `q`.
bool decode(const PackingRequest& q, const std::vector<unsigned char>& in, Particles& p) {
  const auto key = key_bytes(q);
  const size_t head = sizeof kMagic + key.size() + 8;
  if (in.size() < head + 8) return false;
  std::uint64_t sum;
  std::memcpy(&sum, in.data() + in.size() - 8, 8);
  if (sum != fnv1a(in.data(), in.size() - 8)) return false;
  if (std::memcmp(in.data(), kMagic, sizeof kMagic) != 0) return false;
  if (std::memcmp(in.data() + sizeof kMagic, key.data(), key.size()) != 0) return false;
  std::uint64_t n;
  std::memcpy(&n, in.data() + sizeof kMagic + key.size(), 8);
  if (n > (in.size() - head) / 40 || in.size() != head + n * 40 + 8) return false;
  p = Particles{};
  const unsigned char* at = in.data() + head;
  for (auto* a : {&p.x, &p.y, &p.z, &p.diameter}) {
    a->resize(n);
    std::memcpy(a->data(), at, n * 8);
    at += n * 8;
  }
  p.id.resize(n);
  std::memcpy(p.id.data(), at, n * 8);
  return true;
}

bool read_all(const std::string& path, std::vector<unsigned char>& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

void write_entry(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  const std::string tmp = fmt::format("{}.tmp{}", path, static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

std::string default_packing_cache_dir() {
  if (const char* dir = std::getenv("GRANFLOW_CACHE"); dir && *dir) return dir;
  if (const char* home = std::getenv("HOME"); home && *home) return fmt::format("{}/.cache/granflow", home);
  return "";
}

std::string packing_cache_file(const PackingRequest& request, const std::string& dir) {
  const auto key = key_bytes(request);
  return (fs::path(dir) / fmt::format("packing-{:016x}.bin", fnv1a(key.data(), key.size()))).string();
}

Particles cached_packing(const PackingRequest& request, const std::string& dir, bool* hit) {
  if (hit) *hit = false;
  if (dir.empty()) return generate_packing(request);
  const std::string path = packing_cache_file(request, dir);
  std::vector<unsigned char> bytes;
  Particles p;
  if (read_all(path, bytes) && decode(request, bytes, p)) {
    if (hit) *hit = true;
    return p;
  }
  p = generate_packing(request);
  write_entry(path, encode(request, p));
  return p;
}

Particles initial_packing(const Scene& scene, const std::string& cache_dir) {
  if (scene.packing.source == "generate")
    return cached_packing(packing_request(scene), scene.packing.cache ? cache_dir : std::string());
  const PackingContainer box{scene.container.width, scene.container.depth, scene.container.height};
  return read_packing_file(scene.packing.source, box);
}

}  // namespace granflow
