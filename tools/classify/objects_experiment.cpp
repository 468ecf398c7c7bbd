// Seed 3.1.4, figs. 3.4-3.6: object classes from PCA. 360 top views of each of
// three objects, cropped to 35 x 35, are projected onto the first three
// principal components of one object's views; 360 of the 1080 vectors train
// MLHP, MLP and RBF networks with binary-coded outputs, 720 test them.
#include <sstream>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_invoke.h>

#include "decision_map.hpp"
#include "experiments.hpp"
#include "object_views.hpp"

namespace visatec::classify::experiments {

namespace {

constexpr int kComponents = 3;

struct Pca {
  Eigen::RowVectorXd mean;
  Eigen::MatrixXd components;  // one unit vector a column, largest variance first
};

// From the Gram matrix of the centred views (360 x 360, not 1225 x 1225).
Pca principal_components(const Eigen::MatrixXd& x, int count) {
  Pca p;
  p.mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - p.mean;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(centred * centred.transpose());
  p.components.resize(x.cols(), count);
  for (int k = 0; k < count; ++k) {
    const Eigen::Index i = eigen.eigenvalues().size() - 1 - k;
    Eigen::VectorXd v = centred.transpose() * eigen.eigenvectors().col(i);
    v.normalize();
    // A fixed sign: the largest component positive.
    Eigen::Index at;
    v.cwiseAbs().maxCoeff(&at);
    if (v(at) < 0) v = -v;
    p.components.col(k) = v;
  }
  return p;
}

cv::Mat tile(const Eigen::VectorXd& values, bool signed_values, int scale) {
  cv::Mat m(35, 35, CV_64F);
  for (int r = 0; r < 35; ++r)
    for (int c = 0; c < 35; ++c) m.at<double>(r, c) = values(r * 35 + c);
  cv::Mat out;
  if (signed_values) {
    const double a = std::max(1e-12, values.cwiseAbs().maxCoeff());
    m.convertTo(out, CV_8U, 127.5 / a, 127.5);
  } else {
    m.convertTo(out, CV_8U, 255.0);
  }
  cv::resize(out, out, cv::Size(35 * scale, 35 * scale), 0, 0, cv::INTER_NEAREST);
  return out;
}

// Fig. 3.4 (crops every 30 degrees) and fig. 3.5 (mean and ten components).
void write_figures(const std::vector<ObjectViews>& objects, const Settings& s) {
  cv::Mat views, components;
  for (const auto& o : objects) {
    std::vector<cv::Mat> row;
    for (int d = 0; d < 360; d += 30) row.push_back(tile(o.crops.row(d).transpose(), false, 3));
    cv::Mat line;
    cv::hconcat(row, line);
    views.push_back(line);
    const Pca p = principal_components(o.crops, 10);
    std::vector<cv::Mat> pcs = {tile(p.mean.transpose(), false, 3)};
    for (int k = 0; k < 10; ++k) pcs.push_back(tile(p.components.col(k), true, 3));
    cv::hconcat(pcs, line);
    components.push_back(line);
  }
  write_png(s.output / "objects_views.png", views);
  write_png(s.output / "objects_components.png", components);
}

// Fig. 3.6 right: the vectors on the first two components, and the MLHP's
// decisions on the plane through the training mean of the third.
void write_projection_map(const Classifier& c, const Dataset& all, const Dataset& training,
                          const std::filesystem::path& file) {
  MapFrame f;
  const Eigen::RowVectorXd lo = all.features.colwise().minCoeff(), hi = all.features.colwise().maxCoeff();
  const double margin0 = 0.1 * (hi(0) - lo(0)), margin1 = 0.1 * (hi(1) - lo(1));
  f.u0 = lo(0) - margin0;
  f.u1 = hi(0) + margin0;
  f.v0 = lo(1) - margin1;
  f.v1 = hi(1) + margin1;
  const double third = training.features.col(2).mean();
  cv::Mat map = decision_map(c, f, [third](double u, double v) { return Eigen::Vector3d(u, v, third).eval(); });
  std::vector<cv::Point2d> uv;
  std::vector<int> labels;
  for (Eigen::Index i = 0; i < all.size(); ++i) {
    uv.emplace_back(all.features(i, 0), all.features(i, 1));
    labels.push_back(all.labels(i));
  }
  draw_samples(map, f, uv, labels, 3);
  write_png(file, map);
}

// One projection: the vectors, the searches and the table rows.
std::string run_projection(const std::vector<ObjectViews>& objects, int projection, const Settings& settings,
                           Progress& progress) {
  const std::string& basis = objects[std::size_t(projection)].name;
  const std::string topic = "objects (" + basis + " basis)";
  const Pca pca = principal_components(objects[std::size_t(projection)].crops, kComponents);
  Dataset all;
  all.feature_names = {"pc1", "pc2", "pc3"};
  for (const auto& o : objects) all.class_names.push_back(o.name);
  all.features.resize(1080, kComponents);
  all.labels.resize(1080);
  std::vector<Eigen::Index> train_rows, test_rows;
  for (int o = 0; o < 3; ++o) {
    const Eigen::MatrixXd projected = (objects[std::size_t(o)].crops.rowwise() - pca.mean) * pca.components;
    for (int d = 0; d < 360; ++d) {
      const Eigen::Index row = o * 360 + d;
      all.features.row(row) = projected.row(d);
      all.labels(row) = o;
      // Every third view trains: 120 of each object, evenly around the circle.
      (d % 3 == 0 ? train_rows : test_rows).push_back(row);
    }
  }
  const Dataset training = all.subset(train_rows), test = all.subset(test_rows);
  write_csv(all, settings.output / ("objects_pca_" + basis + ".csv"));
  progress(topic + ": 1080 vectors, " + std::to_string(training.size()) + " train, " + std::to_string(test.size()) +
           " test");

  const std::vector<int> sizes = hidden_schedule(std::min(settings.max_hidden_trained, int(training.size())));
  const std::vector<int> rbf_sizes = hidden_schedule(std::min(settings.max_hidden, int(training.size())));
  auto options = [&](ModelKind k) {
    ClassifierOptions o = search_options(k, settings);
    o.code = CodeKind::Binary;
    return o;
  };
  SearchResult mlhp, mlp, rbf;
  tbb::parallel_invoke([&] { mlhp = fewest_hidden(topic, "MLHP", training, options(ModelKind::Mlhp), sizes, progress); },
                       [&] { mlp = fewest_hidden(topic, "MLP", training, options(ModelKind::Mlp), sizes, progress); },
                       [&] { rbf = fewest_hidden(topic, "RBF", training, options(ModelKind::Rbf), rbf_sizes, progress); });
  struct Row {
    const SearchResult* result;
    ModelKind kind;
    int seed_hidden;
  };
  const Row rows[] = {{&mlhp, ModelKind::Mlhp, 2}, {&mlp, ModelKind::Mlp, 3}, {&rbf, ModelKind::Rbf, 8}};
  std::ostringstream md;
  Classifier mlhp_at_seed;
  for (const Row& r : rows) {
    const std::string found = r.result->fewest > 0 ? std::to_string(r.result->fewest)
                                                   : "none up to " + std::to_string(r.result->steps.back().hidden);
    const std::string found_test =
        r.result->fewest > 0 ? std::to_string(r.result->classifier.errors(test)) : std::string("");
    ClassifierOptions o = options(r.kind);
    o.hidden = r.seed_hidden;
    o.stop_when_correct = false;
    ClassifierTraining report;
    const Classifier at_seed = train_classifier(training, o, &report);
    const int seed_test = at_seed.errors(test);
    progress(topic + ": " + r.result->name + " at the seed's " + std::to_string(r.seed_hidden) + ": " +
             std::to_string(report.training_errors) + " training, " + std::to_string(seed_test) + " test errors");
    if (r.kind == ModelKind::Mlhp) mlhp_at_seed = at_seed;
    md << "| " << basis << " | " << r.result->name << " | " << found << " | " << found_test << " | "
       << r.seed_hidden << " | " << report.training_errors << " | " << seed_test << " |\n";
  }
  write_projection_map(mlhp_at_seed, all, training, settings.output / ("objects_mlhp_map_" + basis + ".png"));
  return md.str();
}

}  // namespace

std::string run_objects(const Settings& settings, Progress& progress) {
  const std::vector<ObjectViews> objects = object_views(settings, progress);
  write_figures(objects, settings);
  std::ostringstream md;
  md << "### Object classes from PCA (seed 3.1.4, figs. 3.4-3.6)\n\n"
     << "360 top views in 1-degree steps of each of the power socket, the motor housing and the milk carton "
        "(POV-Ray, workplace scene on black velvet, " << settings.render_size << " x " << settings.render_size
     << " pixels; the camera turns about the object instead of a turntable), the object cropped to its bounding "
        "square and scaled to 35 x 35, projected onto the first three principal components of one object's views "
        "(the seed took its second object, the bridge; here each object in turn). Every third view (120 per "
        "object, 360 in all) trains, the other 720 test; outputs binary-coded (1, 0), (0, 1), (1, 1). Training and "
        "sizes as for the spirals (inputs standardised); at the seed's sizes the best of all initialisations by "
        "training error. Figures: "
        "[objects_views.png](objects_views.png) (fig. 3.4, every 30 degrees), "
        "[objects_components.png](objects_components.png) (fig. 3.5: mean and ten components per object), "
        "[objects_mlhp_map_power_socket.png](objects_mlhp_map_power_socket.png), "
        "[objects_mlhp_map_motor_housing.png](objects_mlhp_map_motor_housing.png), "
        "[objects_mlhp_map_milk_carton.png](objects_mlhp_map_milk_carton.png) (fig. 3.6 right, per basis: the "
        "vectors on components 1 and 2, the regions of the MLHP with the seed's 2 hidden neurons at the training "
        "mean of component 3, grey unreliable).\n\n"
     << "| basis | network | fewest hidden, 100 % training | test errors of 720 there | the seed's size | "
        "training errors | test errors of 720 |\n|---|---|---|---|---|---|---|\n";
  for (const int projection : settings.pca_objects) md << run_projection(objects, projection, settings, progress);
  md << "\n";
  return md.str();
}

}  // namespace visatec::classify::experiments
