#include "sagmill/io/input_files.hpp"

#include <cstdio>
#include <fstream>

#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::io {

namespace fs = std::filesystem;

namespace {

// content_hash, streamed: FNV-1a-64 over the bytes in order, the same value for the same bytes.
std::string stream_hash(const fs::path& path, std::uint64_t* bytes, const std::string& role) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError(role + " file " + path.string() + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(role + " file " + path.string() + ": no such file or unreadable");
  std::uint64_t h = 14695981039346656037ull;
  std::uint64_t n = 0;
  std::vector<char> buf(1u << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < got; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
    n += got;
  }
  if (in.bad()) throw InputError(role + " file " + path.string() + ": read failed");
  *bytes = n;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

}  // namespace

InputFile hash_input_file(std::string role, const fs::path& path) {
  InputFile f;
  f.hash = stream_hash(path, &f.bytes, role);
  f.role = std::move(role);
  f.path = path;
  return f;
}

InputFile input_from_text(std::string role, const fs::path& path, std::string_view content) {
  return {std::move(role), path, content.size(), content_hash(content)};
}

nlohmann::json input_files_json(const std::vector<InputFile>& files) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : files) {
    a.push_back(
        {{"role", f.role}, {"path", f.path.string()}, {"bytes", f.bytes}, {"hash", f.hash}});
  }
  return a;
}

std::vector<InputFile> input_files_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_array()) throw InputError(source + ": the list of input files is not an array");
  std::vector<InputFile> out;
  for (const auto& e : j) {
    if (!e.is_object() || !e.contains("role") || !e["role"].is_string() || !e.contains("path") ||
        !e["path"].is_string() || !e.contains("bytes") || !e["bytes"].is_number_unsigned() ||
        !e.contains("hash") || !e["hash"].is_string()) {
      throw InputError(source + ": an input file entry needs role, path, bytes and hash");
    }
    out.push_back({e["role"].get<std::string>(), e["path"].get<std::string>(),
                   e["bytes"].get<std::uint64_t>(), e["hash"].get<std::string>()});
  }
  return out;
}

std::vector<std::string> changed_input_files(const std::vector<InputFile>& recorded) {
  std::vector<std::string> changed;
  for (const auto& r : recorded) {
    std::string now;
    try {
      now = hash_input_file(r.role, r.path).hash;
    } catch (const InputError&) {
      now = "missing";
    }
    if (now != r.hash) {
      changed.push_back(r.role + " file " + r.path.string() + " (" + r.hash +
                        " when the run began, " + now + " now)");
    }
  }
  return changed;
}

}  // namespace sagmill::io
