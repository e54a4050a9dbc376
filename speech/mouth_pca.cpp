#include "speech/mouth_pca.h"

#include <nlohmann/json.hpp>

#include "config/error.h"
#include "config/schema.h"
#include "config/json_input.h"
#include "speech/speech_config.h"

namespace mien::speech {

MouthPca::MouthPca(std::vector<int> faps, Eigen::VectorXd mean, Eigen::MatrixXd components,
                   std::vector<double> variance_ratio)
    : faps_(std::move(faps)),
      mean_(std::move(mean)),
      components_(std::move(components)),
      variance_ratio_(std::move(variance_ratio)) {
  neutral_residual_ = -(mean_ - components_ * (components_.transpose() * mean_));
  scratch_.resize(static_cast<Eigen::Index>(faps_.size()));
}

double MouthPca::varianceExplained() const {
  double sum = 0;
  for (double v : variance_ratio_) sum += v;
  return sum;
}

void MouthPca::project(const face::FapValues& faps, std::span<double> coordinates) const {
  for (std::size_t d = 0; d < faps_.size(); ++d) {
    scratch_[static_cast<Eigen::Index>(d)] =
        static_cast<double>(faps[static_cast<std::size_t>(faps_[d] - 1)]) -
        mean_[static_cast<Eigen::Index>(d)];
  }
  for (Eigen::Index k = 0; k < components_.cols(); ++k) {
    coordinates[static_cast<std::size_t>(k)] = components_.col(k).dot(scratch_);
  }
}

void MouthPca::backProject(std::span<const double> coordinates, face::FapValues& faps) const {
  const auto dims = static_cast<Eigen::Index>(faps_.size());
  for (Eigen::Index d = 0; d < dims; ++d) {
    double value = mean_[d] + neutral_residual_[d];
    for (Eigen::Index k = 0; k < components_.cols(); ++k)
      value += components_(d, k) * coordinates[static_cast<std::size_t>(k)];
    faps[static_cast<std::size_t>(faps_[static_cast<std::size_t>(d)] - 1)] = static_cast<float>(value);
  }
}

std::string MouthPca::toJson(const std::vector<std::string>& sources) const {
  nlohmann::ordered_json out;
  out["format"] = "mien-mouth-pca";
  out["version"] = 1;
  out["faps"] = faps_;
  const auto rounded = [](double v) { return std::round(v * 1e6) / 1e6; };
  std::vector<double> mean;
  for (Eigen::Index d = 0; d < mean_.size(); ++d) mean.push_back(rounded(mean_[d]));
  out["mean"] = mean;
  nlohmann::ordered_json components = nlohmann::ordered_json::array();
  for (Eigen::Index k = 0; k < components_.cols(); ++k) {
    std::vector<double> column;
    for (Eigen::Index d = 0; d < components_.rows(); ++d) column.push_back(rounded(components_(d, k)));
    components.push_back(column);
  }
  out["components"] = components;
  std::vector<double> ratios;
  for (double v : variance_ratio_) ratios.push_back(rounded(v));
  out["variance_ratio"] = ratios;
  out["variance_explained"] = rounded(varianceExplained());
  out["sources"] = sources;
  return out.dump(1) + "\n";
}

MouthPca MouthPca::fromJson(std::string_view text, std::string_view source) {
  const JsonInput input{source, "speech::MouthPca::load"};
  const auto fail = [&](const std::string& path, std::string_view expected, std::string_view got) {
    return input.error(path, expected, got);
  };
  const nlohmann::json json = input.parse(text);
  const auto kind = [](const nlohmann::json& j) -> std::string { return j.type_name(); };
  if (!json.is_object()) throw fail("the document", "an object", kind(json));
  if (!json.contains("format") || json["format"] != "mien-mouth-pca") {
    throw fail("format", "\"mien-mouth-pca\"", json.contains("format") ? shown(json["format"]) : "nothing");
  }
  if (!json.contains("version") || json["version"] != 1) {
    throw fail("version", "1", json.contains("version") ? shown(json["version"]) : "nothing");
  }
  const auto numbers = [&](const nlohmann::json& j, const std::string& path, std::size_t size) {
    if (!j.is_array()) throw fail(path, "an array of numbers", kind(j));
    if (size && j.size() != size) {
      throw fail(path, std::to_string(size) + " numbers", std::to_string(j.size()));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_number()) throw fail(path + "[" + std::to_string(i) + "]", "a number", kind(j[i]));
      out.push_back(j[i].get<double>());
    }
    return out;
  };
  for (const char* key : {"faps", "mean", "components", "variance_ratio"}) {
    if (!json.contains(key)) throw fail(key, "a value", "nothing");
  }
  std::vector<int> faps;
  for (std::size_t i = 0; const double v : numbers(json["faps"], "faps", 0)) {
    if (v != std::floor(v) || !isSpeechFap(static_cast<int>(v)) ||
        (i > 0 && static_cast<int>(v) <= faps.back())) {
      throw fail("faps[" + std::to_string(i) + "]", "ascending speech FAP numbers (3-18, 43-47, 51-60)",
                 shown(json["faps"][i]));
    }
    faps.push_back(static_cast<int>(v));
    ++i;
  }
  const std::size_t dims = faps.size();
  if (dims == 0) throw fail("faps", "at least one FAP", "none");
  const auto mean_values = numbers(json["mean"], "mean", dims);
  const nlohmann::json& components_json = json["components"];
  if (!components_json.is_array() || components_json.empty()) {
    throw fail("components", "an array of component arrays",
               components_json.is_array() ? "none" : kind(components_json));
  }
  Eigen::MatrixXd components(static_cast<Eigen::Index>(dims),
                             static_cast<Eigen::Index>(components_json.size()));
  for (std::size_t k = 0; k < components_json.size(); ++k) {
    const auto column = numbers(components_json[k], "components[" + std::to_string(k) + "]", dims);
    for (std::size_t d = 0; d < dims; ++d)
      components(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(k)) = column[d];
  }
  const auto ratios = numbers(json["variance_ratio"], "variance_ratio", components_json.size());
  // The components must be orthonormal, or projection is wrong.
  const Eigen::MatrixXd gram = components.transpose() * components;
  const double error = (gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff();
  if (error > 1e-3)
    throw fail("components", "orthonormal columns", "a deviation of " + std::to_string(error));
  Eigen::VectorXd mean =
      Eigen::Map<const Eigen::VectorXd>(mean_values.data(), static_cast<Eigen::Index>(dims));
  return MouthPca(std::move(faps), std::move(mean), std::move(components), ratios);
}

MouthPca MouthPca::load(const std::filesystem::path& file) {
  return fromJson(config::readFile(file, "speech::MouthPca::load"), file.string());
}

MouthPca trainMouthPca(const Eigen::MatrixXd& frames, double min_variance, int max_components,
                       PcaTrainingReport* report) {
  constexpr std::string_view where = "speech::trainMouthPca";
  const auto spec = speechFaps();
  if (frames.cols() != static_cast<Eigen::Index>(spec.size())) {
    throw InputError(errorText(where, "frame width", std::to_string(spec.size()) + " speech FAPs",
                               std::to_string(frames.cols())));
  }
  if (frames.rows() < 2) {
    throw InputError(errorText(where, "training frames", "at least 2", std::to_string(frames.rows())));
  }
  const Eigen::VectorXd mean = frames.colwise().mean().transpose();
  const Eigen::MatrixXd centred = frames.rowwise() - mean.transpose();
  const Eigen::MatrixXd covariance = centred.transpose() * centred / static_cast<double>(frames.rows() - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  const Eigen::VectorXd values = solver.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::MatrixXd vectors = solver.eigenvectors().rowwise().reverse();
  const double total = values.sum();
  if (!(total > 1e-12))
    throw InputError(errorText(where, "training frames", "some motion of the mouth", "no variance"));
  std::vector<double> ratios;
  double explained = 0;
  for (Eigen::Index k = 0; k < values.size() && static_cast<int>(ratios.size()) < max_components; ++k) {
    ratios.push_back(values[k] / total);
    explained += ratios.back();
    if (explained >= min_variance) break;
  }
  Eigen::MatrixXd components = vectors.leftCols(static_cast<Eigen::Index>(ratios.size()));
  // A deterministic sign: each component's largest entry is positive.
  for (Eigen::Index k = 0; k < components.cols(); ++k) {
    Eigen::Index at = 0;
    components.col(k).cwiseAbs().maxCoeff(&at);
    if (components(at, k) < 0) components.col(k) *= -1;
  }
  if (report) {
    report->frames = static_cast<int>(frames.rows());
    report->components = static_cast<int>(ratios.size());
    report->variance_ratio = ratios;
    report->variance_explained = explained;
  }
  return MouthPca(std::vector<int>(spec.begin(), spec.end()), mean, components, ratios);
}

void appendFapFrames(const std::vector<face::FapValues>& frames, std::vector<double>& rows) {
  for (const auto& frame : frames) {
    for (int fap : speechFaps()) rows.push_back(frame[static_cast<std::size_t>(fap - 1)]);
  }
}

}  // namespace mien::speech
