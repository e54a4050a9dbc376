// Every command of the real `mien` executable against bad input of every kind it reads: bad
// configs, meshes, .fap files, streams, audio, timings, text and SSML, numbers, missing files,
// unknown options. Each must exit 2 with one line on stderr in mien's one wording (config/error.h:
// `mien: [PLACE: ]module::function(): what, expected X but got Y`) that names the file or field,
// and never a library's text.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/run_mien.h"

namespace {

namespace fs = std::filesystem;

// The scratch folder and its bad files, written once.
const std::string& dir() {
  static const std::string path = [] {
    const fs::path scratch = fs::path(MIEN_BINARY_DIR) / "tests" / "cli_exit_codes";
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    const auto write = [&](const std::string& name, const std::string& text) {
      std::ofstream(scratch / name, std::ios::binary) << text;
    };
    write("bad_key.yaml", "seed: 3\nliveliness: {overall: 0.5}\nbogus_key: 1\n");
    write("bad_value.yaml", "liveliness: {overall: 7}\n");
    write("bad_script.yaml", "name: s\nstart: a\nscenes:\n  a:\n    on_enter:\n      - goto: nowhere\n");
    write("bad_events.yaml", "events:\n  - {time: 2, desirability: 0.5}\n  - {time: 1, desirability: 2}\n");
    write("bad_personality.yaml", "name: p\ntraits: {openness: 3}\n");
    write("bad_model.yaml", "name: m\nemotions: 5\n");
    write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
    write("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write("bad.gltf", R"({"asset":{"version":"2.0"},"scene":3})");
    write("bad.wrl",
          "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 ] } } }\n");
    write("bad.fap", "2.1 name 25 1\n1 0 x\n");
    write("huge.fap", "2.1 x 25 10000000\n");
    write("bad.stream", std::string("\x05\x00\x00\x00garbage", 11));
    write("bad.wav", "RIFF\x10\x00\x00\x00WAVEfmt garbage");
    write("bad_timings.json",
          R"({"duration": 0.1, "phonemes": [{"phoneme": "b", "start": 0.01, "end": 0.05, "viseme": 99}]})");
    write("deep_timings.json", std::string(100000, '[') + std::string(100000, ']'));
    write("overflow_timings.json", R"({"duration": 1e999, "phonemes": []})");
    write("bad_state.json", R"({"emotion": "x"})");
    write("bad_landmarks.json", "[1, 2, 3]");
    write("bad_overrides.yaml", "regions: 5\n");
    write("bad_serve.yaml", "port: 70000\n");
    write("text.txt", "hello");
    std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
    for (int level = 1; level < 9; ++level) {
      bomb += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
      for (int k = 0; k < 9; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(level - 1);
      bomb += "]\n";
    }
    write("alias_bomb.yaml", bomb + "seed: *a8\n");
    write("nul.yaml", std::string("seed: \0\nbogus: 1\n", 18));
    write("repeated_key.json", R"({"duration": 0.1, "duration": 0.2, "phonemes": []})");
    // A valid WAV for the commands that need one beside bad timings: 0.1 s of silence, 16 kHz mono.
    std::string wav = "RIFF" + std::string("\xA4\x0C\x00\x00", 4) + "WAVEfmt " +
                      std::string("\x10\x00\x00\x00", 4) +
                      std::string("\x01\x00\x01\x00\x80\x3E\x00\x00\x00\x7D\x00\x00\x02\x00\x10\x00", 16) +
                      "data" + std::string("\x80\x0C\x00\x00", 4) + std::string(3200, '\0');
    write("quiet.wav", wav);
    return scratch.string();
  }();
  return path;
}

std::string in(const std::string& name) {
  return dir() + "/" + name;
}
std::string data(const std::string& name) {
  return std::string(MIEN_TEST_DATA) + "/" + name;
}

struct BadInput {
  std::string args;   // after `mien`
  std::string names;  // what stderr must name: the file, the option or the field
};

std::vector<BadInput> badInputs() {
  const std::string out = dir() + "/out";
  const std::string fap = data("fap/example.fap");
  const std::string obj = data("face/tiny.obj");
  return {
      // Usage: unknown commands and options, missing arguments, extra arguments.
      {"frobnicate", "\"frobnicate\""},
      {"fap frobnicate", "\"frobnicate\""},
      {"fap info --bogus " + fap, "--bogus"},
      {"say --frobnicate hi -o " + out + ".mp4", "--frobnicate"},
      {"fap info", "FILE"},
      {"fap encode " + fap, "--output"},
      {"fap info " + fap + " " + fap, "an unexpected argument"},
      {"--dump-default-config no-such-kind", "no-such-kind"},
      // Configs of every kind.
      {"config check behaviour " + in("bad_key.yaml"), in("bad_key.yaml") + ":3:1"},
      {"config check behaviour " + in("bad_value.yaml"), "liveliness.overall"},
      {"config check no-such-kind " + in("bad_key.yaml"), "no-such-kind"},
      {"config check behaviour " + in("missing.yaml"), in("missing.yaml")},
      {"config dump no-such-kind", "no-such-kind"},
      {"behave -o " + out + ".fap --config " + in("bad_key.yaml"), in("bad_key.yaml") + ":3:1"},
      {"serve --stdio --config " + in("bad_serve.yaml"), in("bad_serve.yaml")},
      {"emotion simulate --events " + in("bad_events.yaml") + " --csv " + out + ".csv",
       in("bad_events.yaml")},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out + ".csv --personality " +
           in("bad_personality.yaml"),
       in("bad_personality.yaml")},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out + ".csv --model " +
           in("bad_model.yaml"),
       in("bad_model.yaml")},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out +
           ".csv --model no-such-model",
       "no-such-model"},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out + ".csv --state-in " +
           in("bad_state.json"),
       in("bad_state.json")},
      {"script check " + in("bad_script.yaml"), in("bad_script.yaml") + ":6"},
      {"script run " + in("bad_script.yaml"), in("bad_script.yaml") + ":6"},
      {"serve --stdio --script " + in("bad_script.yaml"), in("bad_script.yaml") + ":6"},
      {"face pose default --overrides " + in("bad_overrides.yaml") + " --fap 3=100",
       in("bad_overrides.yaml")},
      // Meshes.
      {"face info " + in("bad.obj"), in("bad.obj")},
      {"face info " + in("nan.obj"), in("nan.obj")},
      {"face info " + in("bad.gltf"), in("bad.gltf")},
      {"face info " + in("bad.wrl"), in("bad.wrl")},
      {"face info " + in("missing.obj"), in("missing.obj")},
      {"face influence " + in("bad.obj"), in("bad.obj")},
      {"face place-fdp " + obj + " --landmarks " + in("bad_landmarks.json") + " -o " + out + ".fdp.json",
       in("bad_landmarks.json")},
      {"face fit-faps " + obj + " --pose " + in("bad.obj") + " -o " + out + ".fap", in("bad.obj")},
      {"render " + fap + " --model " + in("bad.obj") + " -o " + out + ".mp4", in("bad.obj")},
      // FAP files and streams.
      {"fap info " + in("bad.fap"), in("bad.fap")},
      {"fap info " + in("huge.fap"), in("huge.fap")},
      {"fap encode " + in("bad.fap") + " -o " + out + ".stream", in("bad.fap")},
      {"fap decode " + in("bad.stream") + " -o " + out + ".fap", in("bad.stream")},
      {"face pose default --fap-file " + in("bad.fap"), in("bad.fap")},
      {"render " + in("bad.fap") + " -o " + out + ".mp4", in("bad.fap")},
      {"behave -o " + out + ".fap --speech " + in("bad.fap"), in("bad.fap")},
      {"speech train-pca " + in("bad.fap") + " -o " + out + ".json", in("bad.fap")},
      // Audio and timings.
      {"render " + fap + " --wav " + in("bad.wav") + " -o " + out + ".mp4", in("bad.wav")},
      {"speech animate --wav " + in("bad.wav") + " --text hello --fap " + out + ".fap", in("bad.wav")},
      {"speech animate --wav " + in("missing.wav") + " --text hello --fap " + out + ".fap",
       in("missing.wav")},
      {"speech animate --wav " + in("quiet.wav") + " --timings " + in("bad_timings.json") + " --fap " + out +
           ".fap",
       "viseme"},
      {"speech animate --wav " + in("quiet.wav") + " --timings " + in("deep_timings.json") + " --fap " + out +
           ".fap",
       in("deep_timings.json")},
      {"speech animate --wav " + in("quiet.wav") + " --timings " + in("overflow_timings.json") + " --fap " +
           out + ".fap",
       in("overflow_timings.json")},
      // Text, SSML and marks.
      {"speech say '<speak><audio src=\"x.wav\"/></speak>' --ssml --fap " + out + ".fap --wav " + out +
           ".wav",
       "audio"},
      {"speech say '<speak>unclosed' --ssml --fap " + out + ".fap --wav " + out + ".wav", "SSML"},
      {"speech say hello --voice no-such-voice --fap " + out + ".fap --wav " + out + ".wav", "language"},
      {"say 'hi [wave]' -o " + out + ".mp4", "[wave]"},
      {"speech train-visemes " + in("missing.txt") + " -o " + out + ".json", in("missing.txt")},
      // Numbers: out of range, not numbers, not finite.
      {"behave --seconds nan -o " + out + ".fap", "--seconds"},
      {"behave --fps 7 -o " + out + ".fap", "fps"},
      {"behave --seed abc -o " + out + ".fap", "--seed"},
      {"fap encode " + fap + " -o " + out + ".stream --quant 99", "fap_quant"},
      {"fap encode " + fap + " -o " + out + ".stream --intra -1", "intra_period"},
      {"face pose default --fap 3=abc", "3=abc"},
      {"face pose default --fap 999=1", "999"},
      {"face pose default --fap-file " + fap + " --frame 99", "--frame"},
      {"render " + fap + " -o " + out + ".mp4 --width 3", "3x512"},
      {"render " + fap + " -o " + out + ".mp4 --crf 99", "--crf"},
      {"say hi -o " + out + ".mp4 --fps 7", "--fps"},
      {"say hi -o " + out + ".mp4 --emotion joy=2", "joy"},
      {"say hi -o " + out + ".mp4 --emotion glee=0.5", "glee"},
      {"speech say hello --rate 5000 --fap " + out + ".fap --wav " + out + ".wav", "rate"},
      {"speech say hello --fps 0 --fap " + out + ".fap --wav " + out + ".wav", "--fps"},
      {"speech train-pca " + fap + " -o " + out + ".json --variance 2", "--variance"},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out + ".csv --rate 0", "rate"},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out + ".csv --duration -5",
       "--duration"},
      {"script run " + data("../../config/scripts/quiz.yaml") + " --gap -1", "--gap"},
      {"script run " + data("../../config/scripts/quiz.yaml") + " -o " + out + ".txt", ".txt"},
      {"serve --stdio --fps 7", "fps"},
      {"serve --port 70000", "--port"},
      {"serve --host 0.0.0.0 --port 0", "token"},
      {"serve --state-store redis://", "redis://"},
      {"view --fps 7 --max-seconds 0.1", "--fps"},
      {"view " + in("bad.obj") + " --max-seconds 0.1", in("bad.obj")},
      // Outputs that cannot be written: usage errors naming the option, before any work.
      {"fap encode " + fap + " -o /nonexistent-folder/x.stream", "option --output of `mien fap encode`"},
      {"behave -o " + dir() + " --seconds 0.1", "option --output of `mien behave`"},
      {"say hi -o /proc/version/x.mp4", "option --output of `mien say`"},
      {"render " + fap + " -o " + out + ".mp4 --png-dir /proc/version/frames",
       "option --png-dir of `mien render`"},
      {"speech say hi --fap " + out + ".fap --wav ''", "option --wav of `mien speech say`"},
      // Flags: a count past its type, an empty text.
      {"serve --stdio --frames 99999999999999999999", "--frames"},
      {"speech say '' --fap " + out + ".fap --wav " + out + ".wav", "TEXT"},
      {"say ' ' -o " + out + ".mp4", "TEXT"},
      // Configs: an alias bomb, a NUL byte, a folder.
      {"config check behaviour " + in("alias_bomb.yaml"), in("alias_bomb.yaml") + ":6:10"},
      {"config check behaviour " + in("nul.yaml"), in("nul.yaml") + ":1:7"},
      {"config check behaviour " + dir(), dir()},
      // JSON: a repeated key, a deep emotion state.
      {"speech animate --wav " + in("quiet.wav") + " --timings " + in("repeated_key.json") + " --fap " + out +
           ".fap",
       "a second \"duration\""},
      {"emotion simulate --events " + data("emotion/scene.yaml") + " --csv " + out + ".csv --state-in " +
           in("deep_timings.json"),
       in("deep_timings.json")},
  };
}

TEST(CliExitCodes, EveryBadInputExitsTwoAndSaysWhereAndWhat) {
  int checked = 0;
  for (const BadInput& bad : badInputs()) {
    SCOPED_TRACE("mien " + bad.args);
    const mien::test::CommandResult run =
        mien::test::runCommand(std::string(MIEN_BINARY_DIR) + "/mien " + bad.args + " 2>&1 >/dev/null");
    EXPECT_EQ(run.code, 2) << run.out;
    EXPECT_TRUE(run.out.starts_with("mien: ")) << run.out;
    EXPECT_NE(run.out.find(bad.names), std::string::npos) << "should name " << bad.names << ":\n" << run.out;
    // The one wording, and no library's own text.
    const bool worded =
        run.out.find(" expected ") != std::string::npos && run.out.find(" but got ") != std::string::npos;
    EXPECT_TRUE(worded || run.out.find("(): cannot ") != std::string::npos) << run.out;
    for (const char* leak :
         {"json.exception", "_M_range_check", "stoi", "stod", "what():", "terminate called", "internal error",
          "Run with --help", "The following argument"})
      EXPECT_EQ(run.out.find(leak), std::string::npos) << "leaks \"" << leak << "\":\n" << run.out;
    ++checked;
  }
  EXPECT_GE(checked, 85);
}

}  // namespace
