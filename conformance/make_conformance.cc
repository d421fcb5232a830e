// make_conformance: rebuilds the conformance suite (bitstreams/valid, bitstreams/malformed, both manifests
// and the golden cm stream) from its definitions in conformance/conformance_streams.cc, or checks that the
// committed suite is what they give. Only a deliberate format change regenerates valid streams: they must
// keep decoding in every later version, so an existing valid stream with other bytes is refused unless
// --allow-changed-valid is given.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <string>

#include "codec/encoders/av1_encoder.h"
#include "conformance/conformance_streams.h"
#include "decoder/av1_decoder.h"

namespace {

namespace fs = std::filesystem;

constexpr char kUsage[] =
    "usage: make_conformance --out DIR [--allow-changed-valid] [-q]\n"
    "       make_conformance --check DIR\n"
    "       make_conformance --print-av1\n"
    "\n"
    "Rebuilds the oic conformance suite from its procedural definitions "
    "(conformance/conformance_streams.cc):\n"
    "DIR/valid/*.oic, DIR/malformed/*.oic, DIR/manifest.json, DIR/malformed/manifest.json and the golden cm\n"
    "stream DIR/golden/cm_bvo_v1_shells.bin, where DIR is the repository's bitstreams/ folder. Every file "
    "is\n"
    "written to a temporary file and renamed into place.\n"
    "\n"
    "  --out DIR              write the suite under DIR\n"
    "  --check DIR            write nothing; exit 1 if any file under DIR differs from the definitions, is\n"
    "                         missing, or is a .oic file the manifests do not list\n"
    "  --allow-changed-valid  let --out replace a valid or golden stream whose bytes changed (a deliberate\n"
    "                         format change only; valid and golden streams are frozen)\n"
    "  --print-av1            code the AV1 streams' views with this build's libaom and print their colour\n"
    "                         streams as the definitions hold them frozen (base64 C++ literals), to freeze\n"
    "                         a new AV1 stream (bitstreams/README.md, \"AV1 colour streams\")\n"
    "  -q                     no per-file lines\n"
    "  -h, --help             this text\n";

int Fail(const std::string& message) {
  std::fprintf(stderr, "make_conformance: %s\n", message.c_str());
  return 1;
}

int Check(const fs::path& dir) {
  // Describing the AV1 streams in the manifests takes an AV1 decoder; the streams themselves do not.
  const bool manifests = oic::Av1DecodingAvailable();
  if (!manifests) {
    std::printf("this build decodes no AV1 (OIC_WITH_AV1=OFF): the streams are checked, the manifests not\n");
  }
  auto files = oic::conformance::BuildSuite(manifests);
  if (!files.ok()) return Fail(files.status().ToString());
  int differences = 0;
  std::set<fs::path> expected;
  for (const auto& f : *files) {
    const fs::path path = dir / f.path;
    expected.insert(path.lexically_normal());
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.is_open()) {
      std::fprintf(stderr, "missing   %s\n", f.path.c_str());
      ++differences;
    } else if (bytes != f.bytes) {
      std::fprintf(stderr, "differs   %s\n", f.path.c_str());
      ++differences;
    }
  }
  for (const char* sub : {oic::conformance::kValidDir, oic::conformance::kMalformedDir}) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir / sub, error)) {
      if (entry.path().extension() == ".oic" && !expected.count(entry.path().lexically_normal())) {
        std::fprintf(stderr, "unlisted  %s\n", entry.path().string().c_str());
        ++differences;
      }
    }
  }
  if (differences != 0) {
    return Fail(std::to_string(differences) + " file(s) differ from the definitions under " + dir.string());
  }
  std::printf("%zu files under %s match the definitions\n", files->size(), dir.string().c_str());
  return 0;
}

// The AV1 colour streams libaom writes now, one C++ literal each (adjacent pieces within the column limit).
int PrintAv1() {
  if (oic::Av1EncoderVersion().empty()) return Fail("this build has no AV1 encoder");
  auto valid = oic::conformance::DefineValidStreams(oic::conformance::Av1Source::kEncodeNow);
  if (!valid.ok()) return Fail(valid.status().ToString());
  for (const auto& s : *valid) {
    if (s.av1_encoder.empty()) continue;
    auto streams = oic::conformance::Av1ColourStreams(s.bytes);
    if (!streams.ok()) return Fail(streams.status().ToString());
    std::printf("// %s: %zu colour streams, %s\n", s.name.c_str(), streams->size(), s.av1_encoder.c_str());
    for (const auto& stream : *streams) {
      const std::string text = oic::conformance::Base64(stream);
      constexpr size_t kPiece = 96;
      for (size_t at = 0; at < text.size(); at += kPiece) {
        std::printf("    \"%s\"%s\n", text.substr(at, kPiece).c_str(), at + kPiece < text.size() ? "" : ",");
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, check;
  bool allow_changed_valid = false, quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if ((arg == "--out" || arg == "--check") && i + 1 < argc) {
      (arg == "--out" ? out : check) = argv[++i];
    } else if (arg == "--print-av1") {
      return PrintAv1();
    } else if (arg == "--allow-changed-valid") {
      allow_changed_valid = true;
    } else if (arg == "-q") {
      quiet = true;
    } else {
      return Fail("unknown or incomplete argument '" + arg + "' (see --help)");
    }
  }
  if (out.empty() == check.empty()) return Fail("give exactly one of --out DIR and --check DIR (see --help)");
  if (!check.empty()) return Check(check);
  std::string log;
  const oic::Status written = oic::conformance::WriteSuite(out, allow_changed_valid, quiet ? nullptr : &log);
  std::fputs(log.c_str(), stdout);
  if (!written.ok()) return Fail(written.ToString());
  return 0;
}
