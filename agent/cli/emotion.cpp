// `mien emotion ...`: list the emotion models and simulate event logs for studies.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "agent/cli/commands.h"
#include "config/error.h"
#include "config/schema.h"
#include "emotion/events.h"
#include "emotion/model.h"
#include "emotion/personality.h"
#include "emotion/simulation.h"
#include "emotion/state_json.h"

namespace mien::agent::cli {
namespace {

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out)
    throw RuntimeError(
        errorText("agent::emotion", "cannot write " + path.string(), "a writable path", "a failed write"));
}

std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// PNG plots are the SVG rasterised by ffmpeg's librsvg decoder (ffmpeg is already a dependency).
void writePlot(const std::filesystem::path& path, const std::string& svg) {
  const std::string extension = path.extension().string();
  if (extension == ".svg") return writeFile(path, svg);
  if (extension != ".png") {
    throw InputError(errorText("agent::emotion", "--plot " + quote(path.string()), "a .svg or .png file",
                               quote(extension)));
  }
  const std::filesystem::path temporary = path.string() + ".tmp.svg";
  writeFile(temporary, svg);
  const std::string command = "ffmpeg -nostdin -hide_banner -loglevel error -y -i " +
                              shellQuote(temporary.string()) + " -frames:v 1 " + shellQuote(path.string());
  const int status = std::system(command.c_str());
  std::filesystem::remove(temporary);
  if (status != 0) {
    throw RuntimeError(errorText("agent::emotion", "ffmpeg could not rasterise the plot to " + path.string(),
                                 "exit status 0", std::to_string(status)));
  }
}

}  // namespace

void addEmotionConfigKinds(ConfigKinds& kinds) {
  kinds.add({"emotion-model", "Emotion model: personality, mood, emotions, appraisal rules, expressions",
             [] {
               return config::dump(emotion::ModelConfig{},
                                   "mien emotion model (the default: OCC / ALMA 24, OCEAN, PAD)");
             },
             [](const std::filesystem::path& file) { emotion::loadModel(file); }});
  kinds.add(
      {"emotion-personality", "Personality: a value per trait of a model (checked against the OCC model)",
       [] {
         return config::dump(emotion::PersonalityConfig{},
                             "mien personality (traits of the default OCC model)");
       },
       [](const std::filesystem::path& file) { emotion::loadPersonality(file, emotion::compileModel({})); }});
  kinds.add(
      {"emotion-events", "Timestamped appraisal events (checked against the OCC model)",
       [] {
         emotion::EventLogConfig log;
         log.relations = {{"bob", 0.8}};
         emotion::EventConfig event;
         event.time = 1.0;
         event.label = "gift";
         event.desirability = 0.7;
         log.events.push_back(event);
         return config::dump(log, "mien emotion event log (an example with one event)");
       },
       [](const std::filesystem::path& file) { emotion::loadEvents(file, emotion::compileModel({})); }});
}

void addEmotionCommands(CLI::App& app) {
  auto* command = app.add_subcommand("emotion", "Emotion models, appraisal and simulation");
  command->require_subcommand(1);

  command->add_subcommand("models", "List the shipped emotion models (config/emotion/)")->callback([] {
    for (const emotion::ModelEntry& entry : emotion::shippedModels()) {
      std::cout << entry.name << "\t" << entry.emotions << " emotions, " << entry.mood_axes << " mood axes, "
                << entry.traits << " traits\t" << entry.description << "\n";
    }
  });

  struct Options {
    std::string model = "occ", personality = "average", events, csv, plot, state_in, state_out;
    double rate = 50, duration = -1;
  };
  auto options = std::make_shared<Options>();
  auto* simulate =
      command->add_subcommand("simulate", "Run an event log and write the trajectory as CSV (and a plot)");
  simulate->add_option("--model", options->model, "Shipped model name or YAML file")->capture_default_str();
  simulate->add_option("--personality", options->personality, "Shipped personality name or YAML file")
      ->capture_default_str();
  simulate->add_option("--events", options->events, "Event log (YAML, kind emotion-events)")->required();
  simulate->add_option("--rate", options->rate, "Samples per second (Hz)")->capture_default_str();
  simulate->add_option("--duration", options->duration, "Seconds to simulate (default: last event + 10 s)")
      ->check(finiteNumber(0.0, 86400.0 * 365, true));
  simulate->add_option("--csv", options->csv, "CSV output: time, emotions, mood, expression weights")
      ->required()
      ->check(outputFile());
  simulate->add_option("--plot", options->plot, "Plot output, .svg or .png")->check(outputFile());
  simulate->add_option("--state-in", options->state_in, "Start from a state saved with --state-out (JSON)");
  simulate->add_option("--state-out", options->state_out, "Save the final state as JSON")
      ->check(outputFile());
  simulate->callback([options] {
    const emotion::Model model = emotion::findModel(options->model);
    const std::vector<double> personality = emotion::findPersonality(options->personality, model);
    const emotion::EventLog log = emotion::loadEvents(options->events, model);
    emotion::Engine engine(model, personality);
    if (!options->state_in.empty()) {
      emotion::loadState(engine, config::readFile(options->state_in, "agent::emotion"), options->state_in);
    }
    const emotion::Trajectory trajectory =
        emotion::simulate(engine, log, {.rate = options->rate, .duration = options->duration});
    if (!options->state_out.empty()) writeFile(options->state_out, emotion::saveState(engine));
    writeFile(options->csv, emotion::trajectoryCsv(trajectory));
    if (!options->plot.empty()) {
      const std::string title = "mien emotion simulate: model " + model.name + ", personality " +
                                std::filesystem::path(options->personality).stem().string() + ", events " +
                                std::filesystem::path(options->events).filename().string();
      writePlot(options->plot, emotion::trajectorySvg(trajectory, title));
    }
  });
}

}  // namespace mien::agent::cli
