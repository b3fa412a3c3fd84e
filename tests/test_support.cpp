#include "test_support.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "brdfbake/compiler/bake.h"
#include "chi_square.h"

namespace brdfbake::test {

TempDir::TempDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "brdfbake-test-XXXXXX").string();
  dir_ = ::mkdtemp(templ.data()) ? templ : throw std::runtime_error("mkdtemp failed");
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string bake_json(const TempDir& dir, const std::string& library_json, int threads) {
  const std::string lib = dir.path("library.json"), out = dir.path("out.brdfbake");
  write_text(lib, library_json);
  const auto specs = compiler::load_material_library(lib, {});
  compiler::BakeOptions options;
  options.threads = threads;
  compiler::bake_library(specs, out, options);
  return out;
}

std::unique_ptr<Library> open_library(const std::string& path, SliceChoice choice, SliceSampler sampler) {
  auto lib = std::make_unique<Library>();
  std::string error;
  OpenOptions options;
  options.slice_choice = choice;
  options.sampler = sampler;
  EXPECT_TRUE(lib->open(path, &error, options)) << error;
  return lib;
}

models::Merl measured_table_of(const Material& m) {
  models::Merl out;
  m.brdf().visit([&](const auto& channels) {
    if constexpr (std::is_same_v<std::decay_t<decltype(channels)>, models::MerlChannels>) out = channels.table;
  });
  return out;
}

Vec3 incident(double theta_deg, double phi_deg) {
  const Dir d = incident_dir(theta_deg, phi_deg);
  return {float(d.x), float(d.y), float(d.z)};
}

Dir incident_dir(double theta_deg, double phi_deg) {
  const double t = theta_deg * kPi / 180, p = phi_deg * kPi / 180;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

Dir random_upper_direction(detail::Pcg32& rng, double min_cos) {
  const double z = min_cos + (1 - min_cos) * rng.next_double(), phi = 2 * kPi * rng.next_double(), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

double half_vector_integrand(const BrdfModel& brdf, const Dir& wo, double theta_h, double phi_h) {
  const Dir h{std::sin(theta_h) * std::cos(phi_h), std::sin(theta_h) * std::sin(phi_h), std::cos(theta_h)};
  const double oh = dot(wo, h);
  const Dir wi{2 * oh * h.x - wo.x, 2 * oh * h.y - wo.y, 2 * oh * h.z - wo.z};
  return oh > 0 && wi.z > 0 ? brdf.eval_luminance(wi, wo) * wi.z * 4 * oh : 0.0;
}

double pdf_integral_over_disk(const std::function<double(const Vec3&)>& pdf, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -1 + (i + 0.5) * 2.0 / n, y = -1 + (j + 0.5) * 2.0 / n, s2 = x * x + y * y;
      if (s2 >= 1) continue;
      const double k = std::sqrt(2 - s2);
      sum += pdf(Vec3{float(x * k), float(y * k), float(1 - s2)});
    }
  return sum * 2 * 4.0 / (double(n) * n);
}

std::unique_ptr<const ParsedMaterial> parse_material(const std::string& entry) {
  TempDir dir;
  write_text(dir.path("lib.json"), library_json({entry}));
  auto parsed = std::make_unique<ParsedMaterial>();
  parsed->spec = std::move(compiler::load_material_library(dir.path("lib.json"), {}).at(0));
  parsed->brdf = compiler::make_brdf(parsed->spec);
  return parsed;
}

}  // namespace brdfbake::test

namespace brdfbake::test {

const std::vector<CatalogueEntry>& analytic_catalogue() {
  static const std::vector<CatalogueEntry> all = {
      {"lambert", R"({"name": "lambert", "model": "lambert", "params": {"albedo": 0.8}})"},
      {"lewis", R"({"name": "lewis", "model": "lewis", "params": {"kd": 0.3, "ks": 0.6, "n": 50}})"},
      {"blinn", R"({"name": "blinn", "model": "blinn", "params": {"kd": 0.3, "ks": 0.7, "n": 100}})"},
      {"ward", R"({"name": "ward", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.3, "alpha_x": 0.1}})"},
      {"ward_duer_aniso", R"({"name": "ward_duer_aniso", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.4, "alpha_x": 0.08, "alpha_y": 0.25, "variant": "duer"}})", true},
      {"ward_balanced", R"({"name": "ward_balanced", "model": "ward", "params": {"rho_d": 0.2, "rho_s": 0.5, "alpha_x": 0.2, "variant": "balanced"}})"},
      {"cook_torrance", R"({"name": "cook_torrance", "model": "cook_torrance", "params": {"kd": 0.2, "ks": 0.8, "m": 0.2, "n": 1.5}})"},
      {"cook_torrance_f0", R"({"name": "cook_torrance_f0", "model": "cook_torrance", "params": {"kd": 0.1, "ks": 0.9, "m": 0.3, "f0": 0.6}})"},
      {"ashikhmin_shirley", R"({"name": "ashikhmin_shirley", "model": "ashikhmin_shirley", "params": {"rd": 0.4, "rs": 0.3, "nu": 200, "nv": 20}})", true},
      {"beard_maxwell", R"({"name": "beard_maxwell", "model": "beard_maxwell", "params": {"n": 0.47, "k": 2.83, "rho_fs": 0.7, "rho_d": 0.5, "rho_v": 0.2}})"},
      {"coupled", R"({"name": "coupled", "model": "coupled", "params": {"rd": 0.6, "f0": 0.05, "roughness": 0.2}})"},
      {"htsg", R"({"name": "htsg", "model": "htsg", "slices": 30, "params": {"sigma_um": 0.5, "tau_um": 3, "lambda_nm": 800, "a": 0.1}})", false, true},
      {"lafortune", R"({"name": "lafortune", "model": "lafortune", "params": {"rho_d": 0.2, "lobes": [{"cx": -0.9, "cy": -0.6, "cz": 0.7, "n": 30, "rho_s": [0.8, 0.6, 0.4]}, {"cx": 0.3, "cy": 0.3, "cz": 0.9, "n": 3, "rho_s": 0.3}]}})", true},
      {"minnaert", R"({"name": "minnaert", "model": "minnaert", "params": {"rho": 0.8, "k": 0.5}})"},
      {"oren_nayar", R"({"name": "oren_nayar", "model": "oren_nayar", "params": {"rho": 0.9, "sigma_deg": 30}})"},
      {"phong", R"({"name": "phong", "model": "phong", "params": {"kd": 0.3, "ks": 0.6, "n": 50}})"},
      {"poulin_fournier", R"({"name": "poulin_fournier", "model": "poulin_fournier", "slices": 10, "phi_slices": 4, "params": {"kd": 0.3, "ks": 0.6, "n": 40, "spacing": 0.5, "height": 0, "tangent_deg": 30}})", true, true},
      {"schlick_single", R"({"name": "schlick_single", "model": "schlick_single", "params": {"c": 0.5, "r": 0.1, "p": 0.3}})", true},
      {"schlick_double", R"({"name": "schlick_double", "model": "schlick_double", "params": {"c": 0.05, "r": 0.02, "p": 1, "c2": 0.9, "r2": 0.4, "p2": 1}})"},
      {"strauss", R"({"name": "strauss", "model": "strauss", "params": {"color": [0.9, 0.6, 0.2], "smoothness": 0.7, "metalness": 0.5}})"},
  };
  return all;
}

const std::vector<CatalogueEntry>& stress_catalogue() {
  static const std::vector<CatalogueEntry> all = {
      {"lambert_rgb", R"({"name": "lambert_rgb", "model": "lambert", "params": {"albedo": [1, 0.5, 0]}})"},
      {"lewis_1e4", R"({"name": "lewis_1e4", "model": "lewis", "params": {"kd": 0, "ks": 1, "n": 10000}})"},
      {"blinn_1e4", R"({"name": "blinn_1e4", "model": "blinn", "params": {"kd": 0.01, "ks": 1, "n": 10000}})"},
      {"phong_1e4", R"({"name": "phong_1e4", "model": "phong", "params": {"kd": 0, "ks": 1, "n": 10000}})"},
      {"phong_rough", R"({"name": "phong_rough", "model": "phong", "params": {"kd": 0.2, "ks": 0.8, "n": 1}})"},
      {"ward_001", R"({"name": "ward_001", "model": "ward", "params": {"rho_d": 0, "rho_s": 1, "alpha_x": 0.01}})"},
      {"ward_duer_001", R"({"name": "ward_duer_001", "model": "ward", "params": {"rho_d": 0.05, "rho_s": 0.5, "alpha_x": 0.01, "alpha_y": 0.3, "variant": "duer"}})", true},
      {"ward_balanced_rough", R"({"name": "ward_balanced_rough", "model": "ward", "params": {"rho_d": 0, "rho_s": 1, "alpha_x": 1, "variant": "balanced"}})"},
      {"cook_torrance_sharp", R"({"name": "cook_torrance_sharp", "model": "cook_torrance", "params": {"kd": 0, "ks": 1, "m": 0.02, "n": 1.5}})"},
      {"cook_torrance_rough_rgb", R"({"name": "cook_torrance_rough_rgb", "model": "cook_torrance", "params": {"kd": [0.5, 0.2, 0.1], "ks": 0.8, "m": 1, "f0": [0.9, 0.6, 0.3]}})"},
      {"ashikhmin_shirley_1e4", R"({"name": "ashikhmin_shirley_1e4", "model": "ashikhmin_shirley", "params": {"rd": 0, "rs": 1, "nu": 10000}})"},
      {"ashikhmin_shirley_aniso", R"({"name": "ashikhmin_shirley_aniso", "model": "ashikhmin_shirley", "params": {"rd": 0.1, "rs": 0.5, "nu": 10, "nv": 3000}})", true},
      {"beard_maxwell_grazing", R"({"name": "beard_maxwell_grazing", "model": "beard_maxwell", "params": {"n": 1.5, "rho_fs": 1, "sigma_deg": 3, "rho_d": 0, "rho_v": 0.5}})"},
      {"beard_maxwell_shadowed", R"({"name": "beard_maxwell_shadowed", "model": "beard_maxwell", "params": {"n": 0.47, "k": 2.83, "rho_fs": 0.7, "sigma_deg": 30, "tau_deg": 20, "omega_deg": 5, "rho_d": 0.1, "rho_v": 0.1}})"},
      {"coupled_smooth", R"({"name": "coupled_smooth", "model": "coupled", "params": {"rd": 0.8, "f0": 0.04, "roughness": 0.03}})"},
      {"coupled_rough_rgb", R"({"name": "coupled_rough_rgb", "model": "coupled", "params": {"rd": [0.9, 0.5, 0.1], "f0": 0.5, "roughness": 1}})"},
      {"htsg_smooth", R"({"name": "htsg_smooth", "model": "htsg", "slices": 30, "params": {"sigma_um": 0.05, "tau_um": 1, "lambda_nm": 550, "a": 0.05}})", false, true},
      {"htsg_rough", R"({"name": "htsg_rough", "model": "htsg", "slices": 30, "params": {"sigma_um": 2, "tau_um": 3, "n": 0.47, "k": 2.83}})", false, true},
      {"lafortune_sharp", R"({"name": "lafortune_sharp", "model": "lafortune", "params": {"rho_d": 0, "lobes": [{"cx": -1, "cy": -1, "cz": 1, "n": 10000, "rho_s": 1}]}})"},
      {"lafortune_retro_aniso", R"({"name": "lafortune_retro_aniso", "model": "lafortune", "params": {"rho_d": 0.1, "lobes": [{"cx": 0.2, "cy": 1, "cz": 0.7, "n": 50, "rho_s": 2}, {"cx": -1, "cy": -0.9, "cz": 0.8, "n": 500, "rho_s": 5}]}})", true},
      {"minnaert_k02", R"({"name": "minnaert_k02", "model": "minnaert", "params": {"rho": 0.8, "k": 0.2}})"},
      {"minnaert_k0", R"({"name": "minnaert_k0", "model": "minnaert", "params": {"rho": 0.5, "k": 0}})"},
      {"minnaert_k18", R"({"name": "minnaert_k18", "model": "minnaert", "params": {"rho": 0.8, "k": 1.8}})"},
      {"oren_nayar_smooth", R"({"name": "oren_nayar_smooth", "model": "oren_nayar", "params": {"rho": 0.5, "sigma_deg": 0}})"},
      {"oren_nayar_rough", R"({"name": "oren_nayar_rough", "model": "oren_nayar", "params": {"rho": 1, "sigma_deg": 90}})"},
      {"poulin_fournier_sharp", R"({"name": "poulin_fournier_sharp", "model": "poulin_fournier", "slices": 6, "phi_slices": 4, "params": {"kd": 0.1, "ks": 0.9, "n": 1000, "spacing": 2, "height": -0.5, "tangent_deg": -20}})", true, true},
      {"poulin_fournier_tall", R"({"name": "poulin_fournier_tall", "model": "poulin_fournier", "slices": 6, "phi_slices": 4, "params": {"kd": 0.8, "ks": 0.2, "n": 5, "spacing": 0, "height": 0.9}})", true, true},
      {"schlick_single_sharp", R"({"name": "schlick_single_sharp", "model": "schlick_single", "params": {"c": 0.9, "r": 0.001, "p": 1}})"},
      {"schlick_single_aniso", R"({"name": "schlick_single_aniso", "model": "schlick_single", "params": {"c": 0.2, "r": 0.05, "p": 0.02}})", true},
      {"schlick_double_aniso", R"({"name": "schlick_double_aniso", "model": "schlick_double", "params": {"c": 0.1, "r": 0.01, "p": 1, "c2": [0.9, 0.5, 0.2], "r2": 0.3, "p2": 0.1}})", true},
      {"strauss_mirrorlike", R"({"name": "strauss_mirrorlike", "model": "strauss", "params": {"color": 0.9, "smoothness": 1, "metalness": 1}})"},
      {"strauss_matte", R"({"name": "strauss_matte", "model": "strauss", "params": {"color": 0.5, "smoothness": 0, "metalness": 0}})"},
  };
  return all;
}

// Crests thinner than the evaluation image's spacing (crest_axis): along h.x = 0, along h.y = 0,
// both at once in different channels, Ashikhmin–Shirley's and Poulin–Fournier's streak along
// the cylinders.
const std::vector<CatalogueEntry>& crest_catalogue() {
  static const std::vector<CatalogueEntry> all = {
      {"ward_crest_x", R"({"name": "ward_crest_x", "model": "ward", "params": {"rho_d": 0.2, "rho_s": 0.7, "alpha_x": 0.001, "alpha_y": 0.5}})", true},
      {"ward_duer_crest_y", R"({"name": "ward_duer_crest_y", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.5, "alpha_x": 0.4, "alpha_y": 0.002, "variant": "duer"}})", true},
      {"ward_crests_rgb", R"({"name": "ward_crests_rgb", "model": "ward", "params": {"rho_d": 0.1, "rho_s": 0.6, "alpha_x": [0.001, 0.3, 0.3], "alpha_y": [0.3, 0.3, 0.003]}})", true},
      {"ashikhmin_crest_y", R"({"name": "ashikhmin_crest_y", "model": "ashikhmin_shirley", "params": {"rd": 0.2, "rs": 0.5, "nu": 1, "nv": 1000000}})", true},
      {"poulin_fournier_streak", R"({"name": "poulin_fournier_streak", "model": "poulin_fournier", "slices": 8, "phi_slices": 4, "params": {"kd": 0.1, "ks": 0.9, "n": 1000000, "spacing": 0.5, "height": 0, "tangent_deg": 30}})", true, true},
  };
  return all;
}

std::vector<std::string> catalogue_entries() {
  std::vector<std::string> out;
  for (const auto& c : analytic_catalogue()) out.push_back(c.json);
  return out;
}

std::string library_json(const std::vector<std::string>& entries, const std::string& defaults) {
  std::string s = "{ ";
  if (!defaults.empty()) s += "\"defaults\": " + defaults + ", ";
  s += "\"materials\": [";
  for (std::size_t i = 0; i < entries.size(); ++i) s += (i ? ", " : "") + entries[i];
  return s + "] }";
}

CliRun brdfbake(const TempDir& dir, const std::string& args) {
  const std::string out = dir.path("stdout.txt"), err = dir.path("stderr.txt");
  const std::string command = std::string("\"") + BRDFBAKE_CLI + "\" " + args + " > \"" + out + "\" 2> \"" + err + "\"";
  CliRun r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_bytes(out);
  r.err = read_bytes(err);
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

void expect_samples_follow_pdf(const Material& m, const std::vector<double>& thetas_deg, double phi_deg, int samples) {
  for (const double theta : thetas_deg) {
    const Vec3 wo = incident(theta, phi_deg);
    std::vector<Vec3> dirs;
    detail::Pcg32 rng(3);
    for (int i = 0; i < samples; ++i) {
      const BsdfSample s = m.sample(wo, UniformSource(rng));
      ASSERT_TRUE(s.ok()) << m.name() << " θ=" << theta;
      dirs.push_back(s.wi);
    }
    const ChiSquareResult r = chi_square(dirs, [&](const Vec3& wi) { return double(m.pdf(wo, wi)); });
    EXPECT_GE(r.p_value, sidak(0.01, int(thetas_deg.size()))) << m.name() << " θ=" << theta << ": " << r.detail;
    EXPECT_NEAR(r.pdf_integral, 1.0, 5e-3) << m.name() << " θ=" << theta;
  }
}

}  // namespace brdfbake::test
