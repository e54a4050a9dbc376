// `mien speech ...`: speak text into a WAV, a FAP track and timings; animate external timings;
// train the PCA space of mouth shapes.
#include <fstream>
#include <iostream>
#include <memory>

#include "agent/cli/commands.h"
#include "agent/live_agent.h"
#include "config/error.h"
#include "face/fap_file.h"
#include "speech/align.h"
#include "speech/audio_file.h"
#include "speech/espeak_engine.h"
#include "speech/speak.h"
#include "speech/timings.h"
#include "speech/viseme_recognizer.h"
#include "speech/wav.h"

namespace mien::agent::cli {
namespace {

void writeText(const std::filesystem::path& file, const std::string& text, std::string_view where) {
  std::ofstream stream(file, std::ios::binary);
  stream << text;
  if (!stream)
    throw RuntimeError(errorText(where, "cannot write file " + file.string(), "a writable path", "an error"));
}

struct SpeechOutputs {
  std::string fap;
  std::string wav;
  std::string timings;
  std::string emotion;
  std::string emotion_model = "ekman";
  double fps = 25;
};

void addOutputOptions(CLI::App* command, SpeechOutputs& out, bool wav) {
  command->add_option("--fap", out.fap, "Output MPEG-4 FAP 2.1 file")->required()->check(outputFile());
  if (wav)
    command->add_option("--wav", out.wav, "Output WAV file (mono 16-bit)")->required()->check(outputFile());
  command->add_option("--timings", out.timings, "Output timings JSON (phonemes, visemes, words; seconds)")
      ->check(outputFile());
  command->add_option("--emotion", out.emotion,
                      "Expression while speaking: expressions of the emotion model, NAME=INTENSITY[,...]");
  command->add_option("--emotion-model", out.emotion_model, "Emotion model whose expressions --emotion names")
      ->capture_default_str();
  command->add_option("--fps", out.fps, "Frames per second of the FAP track")
      ->check(finiteNumber(1.0, 1000.0));
}

void writeOutputs(const speech::Speech& spoken, const SpeechOutputs& out, bool wav) {
  face::FapSequence sequence = spoken.faps;
  sequence.name = "mien-speech";
  face::writeFapFile(out.fap, sequence);
  if (wav) speech::writeWav(out.wav, {spoken.utterance.sample_rate, spoken.utterance.pcm});
  if (!out.timings.empty()) {
    writeText(out.timings, speech::formatTimings(spoken.utterance, spoken.plan), "agent::speechSay");
  }
  std::cout << "{\"duration\":" << spoken.utterance.duration() << ",\"frames\":" << spoken.faps.frames.size()
            << ",\"phonemes\":" << spoken.utterance.phonemes.size()
            << ",\"words\":" << spoken.utterance.words.size() << "}\n";
}

}  // namespace

void addSpeechConfigKinds(ConfigKinds& kinds) {
  const auto shipped = [](const char* name) { return speech::shippedSpeechDir() / name; };
  kinds.add({"speech-phonemes",
             "espeak-ng mnemonics to MPEG-4 visemes for one language (config/speech/phonemes-*.yaml)",
             [shipped] {
               return config::dump(speech::loadPhonemeTable(shipped("phonemes-en.yaml")),
                                   "Phonemes to visemes (shipped English table)");
             },
             [](const std::filesystem::path& file) { speech::loadPhonemeTable(file); }});
  kinds.add({"speech-visemes",
             "the 15 MPEG-4 viseme targets, co-articulation and legibility (config/speech/visemes.yaml)",
             [shipped] {
               return config::dump(speech::loadVisemeConfig(shipped("visemes.yaml")),
                                   "Viseme targets (shipped)");
             },
             [](const std::filesystem::path& file) { speech::loadVisemeConfig(file); }});
  kinds.add({"speech-articulation",
             "how the emotion model's expressions shape articulation (config/speech/articulation.yaml)",
             [shipped] {
               return config::dump(speech::loadArticulationConfig(shipped("articulation.yaml")),
                                   "Articulation styles of expressions (shipped)");
             },
             [](const std::filesystem::path& file) { speech::loadArticulationConfig(file); }});
}

void addSpeechCommands(CLI::App& app) {
  auto* command = app.add_subcommand("speech", "Speak text with lip-synced FAPs; train the mouth-shape PCA");
  command->require_subcommand(1);

  struct SayOptions {
    std::string text;
    speech::TtsRequest request;
    SpeechOutputs out;
  };
  auto say = std::make_shared<SayOptions>();
  auto* say_command =
      command->add_subcommand("say", "Synthesise TEXT with espeak-ng: WAV, FAP track and timings");
  say_command->add_option("TEXT", say->text, "UTF-8 text (or SSML with --ssml)")
      ->required()
      ->check(wordsToSay());
  say_command->add_option("--voice", say->request.voice,
                          "espeak-ng voice or language (en, en-us, fr, de, es ...)");
  say_command->add_flag("--ssml", say->request.ssml, "TEXT is SSML");
  say_command->add_option("--rate", say->request.rate, "Words per minute, 80-450")->check(wholeNumber(80, 450));
  say_command->add_option("--pitch", say->request.pitch, "Pitch 0-100 (50: the voice's own)")
      ->check(wholeNumber(0, 100));
  addOutputOptions(say_command, say->out, true);
  say_command->callback([say] {
    const speech::SpeechAssets assets = speech::loadShippedSpeechAssets();
    const speech::ExpressionInput expression =
        say->out.emotion.empty()
            ? speech::ExpressionInput{}
            : expressionOfModel(emotion::findModel(say->out.emotion_model), say->out.emotion,
                                assets.articulation, "agent::speechSay");
    speech::TtsRequest request = say->request;
    request.text = say->text;
    speech::EspeakEngine espeak;
    writeOutputs(speech::speak(espeak, request, assets, expression, say->out.fps), say->out, true);
  });

  struct AnimateOptions {
    std::string wav;
    std::string timings;
    std::string text;
    std::string timings_out;
    std::string voice = "en";
    SpeechOutputs out;
  };
  auto animate = std::make_shared<AnimateOptions>();
  auto* animate_command = command->add_subcommand(
      "animate",
      "Lip-sync any voice's audio: from its phoneme or word timings (--timings), from its text (--text, "
      "forced alignment), or from the audio alone (visemes recognised)");
  animate_command
      ->add_option("--wav", animate->wav,
                   "Input audio: WAV (any rate, 8-32 bit, float), FLAC, Ogg Vorbis/Opus or MP3")
      ->required();
  auto* timings_option = animate_command->add_option("--timings", animate->timings,
                                                     "Input timings JSON (phonemes and/or words, seconds)");
  animate_command
      ->add_option("--text", animate->text,
                   "The words spoken in the audio (UTF-8): espeak-ng phonemises them and they are aligned to "
                   "the audio")
      ->excludes(timings_option);
  animate_command
      ->add_option("--timings-out", animate->timings_out,
                   "Output timings JSON of the phonemes and words as timed (with --text, or alone)")
      ->check(outputFile());
  animate_command->add_option("--voice", animate->voice,
                              "Language of the speech (phoneme table; phonemises words and --text)");
  animate_command->add_option("--fap", animate->out.fap, "Output MPEG-4 FAP 2.1 file")
      ->required()
      ->check(outputFile());
  animate_command->add_option(
      "--emotion", animate->out.emotion,
      "Expression while speaking: expressions of the emotion model, NAME=INTENSITY[,...]");
  animate_command
      ->add_option("--emotion-model", animate->out.emotion_model,
                   "Emotion model whose expressions --emotion names")
      ->capture_default_str();
  animate_command->add_option("--fps", animate->out.fps, "Frames per second")
      ->check(finiteNumber(1.0, 1000.0));
  animate_command->callback([animate] {
    const speech::SpeechAssets assets = speech::loadShippedSpeechAssets();
    const speech::ExpressionInput expression =
        animate->out.emotion.empty()
            ? speech::ExpressionInput{}
            : expressionOfModel(emotion::findModel(animate->out.emotion_model), animate->out.emotion,
                                assets.articulation, "agent::speechAnimate");
    speech::EspeakEngine espeak;
    speech::Utterance utterance;
    if (!animate->timings.empty()) {
      utterance = speech::readExternalUtterance(animate->wav, animate->timings, animate->voice, &espeak);
    } else if (!animate->text.empty()) {
      utterance = speech::alignText(espeak, speech::readAudioFile(animate->wav), animate->text, animate->voice);
    } else {
      utterance = speech::recognizeSpeech(speech::loadShippedVisemeModel(), assets.table("en"),
                                          speech::readAudioFile(animate->wav),
                                          speech::languageOfVoice(animate->voice));
    }
    const speech::Speech spoken =
        speech::animateUtterance(std::move(utterance), assets, expression, animate->out.fps);
    face::FapSequence sequence = spoken.faps;
    sequence.name = "mien-speech";
    face::writeFapFile(animate->out.fap, sequence);
    if (!animate->timings_out.empty()) {
      writeText(animate->timings_out, speech::formatTimings(spoken.utterance, spoken.plan),
                "agent::speechAnimate");
    }
    std::cout << "{\"duration\":" << spoken.utterance.duration()
              << ",\"frames\":" << spoken.faps.frames.size() << "}\n";
  });

  struct TrainVisemesOptions {
    std::string corpus;
    std::string output;
  };
  auto train_visemes = std::make_shared<TrainVisemesOptions>();
  auto* train_visemes_command = command->add_subcommand(
      "train-visemes", "Learn the viseme classes of audio-only lip-sync from espeak-ng speech of a text corpus");
  train_visemes_command
      ->add_option("CORPUS", train_visemes->corpus,
                   "Text corpus (.txt, one sentence a line, `voice: xx` lines switch the voice)")
      ->required();
  train_visemes_command->add_option("-o,--output", train_visemes->output, "Output model JSON")
      ->required()
      ->check(outputFile());
  train_visemes_command->callback([train_visemes] {
    speech::EspeakEngine espeak;
    std::vector<speech::PhonemeTable> tables;
    for (const auto& language : speech::shippedLanguages()) tables.push_back(speech::loadShippedPhonemeTable(language));
    const std::filesystem::path corpus = train_visemes->corpus;
    const speech::VisemeModel model =
        speech::trainVisemeModel(espeak, config::readFile(corpus, "agent::speechTrainVisemes"), tables);
    writeText(train_visemes->output, model.toJson({corpus.filename().string()}), "agent::speechTrainVisemes");
    int frames = 0;
    for (int n : model.frames) frames += n;
    std::cout << "{\"frames\":" << frames << "}\n";
  });

  struct TrainOptions {
    std::vector<std::string> files;
    std::string output;
    double variance = 0.99;
    int max_components = 12;
    double fps = 100;
  };
  auto train = std::make_shared<TrainOptions>();
  auto* train_command = command->add_subcommand(
      "train-pca", "Learn the PCA space of mouth shapes from .fap files and/or text corpora (.txt)");
  train_command
      ->add_option("FILES", train->files,
                   ".fap files (their speech FAPs per frame) or .txt corpora (one sentence a line, "
                   "`voice: xx` lines switch the voice; synthesised with espeak-ng and co-articulated "
                   "from the viseme targets)")
      ->required();
  train_command->add_option("-o,--output", train->output, "Output model JSON")
      ->required()
      ->check(outputFile());
  train_command->add_option("--variance", train->variance, "Keep the fewest components explaining this share")
      ->check(finiteNumber(0.5, 1.0));
  train_command->add_option("--max-components", train->max_components, "At most this many components")
      ->check(CLI::Range(1, speech::kMaxComponents));
  train_command->add_option("--fps", train->fps, "Sampling rate of text corpora, frames per second")
      ->check(finiteNumber(1.0, 1000.0));
  train_command->callback([train] {
    std::vector<double> rows;
    std::vector<std::string> sources;
    std::unique_ptr<speech::EspeakEngine> espeak;
    for (const std::filesystem::path file : train->files) {
      if (file.extension() == ".fap") {
        const face::FapSequence sequence = readFapFileWarning(file);
        std::vector<face::FapValues> frames;
        for (const auto& frame : sequence.frames) frames.push_back(frame.values);
        speech::appendFapFrames(frames, rows);
      } else if (file.extension() == ".txt") {
        if (!espeak) espeak = std::make_unique<speech::EspeakEngine>();
        const auto dir = speech::shippedSpeechDir();
        std::vector<speech::PhonemeTable> tables;
        for (const auto& language : speech::shippedLanguages())
          tables.push_back(speech::loadShippedPhonemeTable(language));
        const auto frames =
            speech::corpusTrainingFrames(*espeak, config::readFile(file, "agent::speechTrainPca"),
                                         speech::loadVisemeConfig(dir / "visemes.yaml"), tables, train->fps);
        rows.insert(rows.end(), frames.begin(), frames.end());
      } else {
        throw InputError(errorText("agent::speechTrainPca", "training file " + file.string(),
                                   "a .fap or .txt file", quote(file.extension().string())));
      }
      sources.push_back(file.filename().string());
    }
    const auto width = static_cast<Eigen::Index>(speech::speechFaps().size());
    const Eigen::Index count = static_cast<Eigen::Index>(rows.size()) / width;
    const Eigen::MatrixXd frames =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            rows.data(), count, width);
    speech::PcaTrainingReport report;
    const speech::MouthPca model =
        speech::trainMouthPca(frames, train->variance, train->max_components, &report);
    writeText(train->output, model.toJson(sources), "agent::speechTrainPca");
    std::cout << "frames " << report.frames << ", components " << report.components << ", variance explained "
              << report.variance_explained << "\n";
    for (std::size_t k = 0; k < report.variance_ratio.size(); ++k) {
      std::cout << "  PC" << k + 1 << " " << report.variance_ratio[k] << "\n";
    }
  });
}

}  // namespace mien::agent::cli
