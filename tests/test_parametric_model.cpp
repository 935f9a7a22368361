// A model as a function of its parameters (model/parametric_model.hpp), from a model file
// (io::load_model_family) and from code.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <thread>

#include "helpers.hpp"
#include "underact/core/error.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/builder.hpp"

using namespace underact;

TEST(ParametricModel, ScaledParametersChangeTheModelAsTheirExpressions) {
  // m_SU enters the swinging unit's mass and inertia (m_SU L34^2 / 12): its block of the mass
  // matrix scales with it; L34 enters the constraint (48) and the initial positions.
  const std::string file = test::example("acroboter_planar.yaml");
  const ParametricModel family = io::load_model_family(file);
  const Model nominal = io::load_model_file(file);
  const Model heavy = family.scaled({{"m_SU", 1.2}});
  const Eigen::MatrixXd M0 = nominal.mass_matrix(), M1 = heavy.mass_matrix();
  const auto& c = nominal.coordinate_names();
  for (int i = 0; i < nominal.n(); ++i)
    for (int j = 0; j < nominal.n(); ++j) {
      const bool su = c[i][1] >= '3' && c[j][1] >= '3';  // x3, z3, x4, z4
      EXPECT_NEAR(M1(i, j), (su ? 1.2 : 1.0) * M0(i, j), 1e-12) << c[i] << ", " << c[j];
    }
  const Model wide = family.scaled({{"L34", 1.1}});
  EXPECT_NEAR(wide.initial_positions()[5] - wide.initial_positions()[3], 0.55, 1e-12);  // x4 - x3
  EXPECT_EQ(family.build({{"m_SU", 6.0}}).mass_matrix(), heavy.mass_matrix());
  // the nominal build is the model of the file, to the last bit
  EXPECT_EQ(family.build().mass_matrix(), nominal.mass_matrix());
  EXPECT_EQ(family.build().gravity_force(), nominal.gravity_force());
  EXPECT_EQ(family.nominal("m_CC"), 0.5);
  try {
    family.scaled({{"m_XX", 1.1}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "parameters.m_XX");
    EXPECT_NE(std::string(e.what()).find("m_SU"), std::string::npos) << "names the parameters";
  }
}

TEST(ParametricModel, ItsBuildsNeedNoFile) {
  // The family of a copy of the spatial robot's model file, the copy then deleted: its builds
  // walk the files as parsed when it was loaded.
  const auto dir = std::filesystem::temp_directory_path() / "underact_parametric_model";
  std::filesystem::create_directories(dir);
  const std::string copy = (dir / "spatial.yaml").string();
  io::write_text_file(copy, io::read_text_file(test::example("acroboter_spatial.yaml")));
  const ParametricModel family = io::load_model_family(copy);
  std::filesystem::remove(copy);
  ASSERT_FALSE(std::filesystem::exists(copy));
  const Model light = family.scaled({{"m_SU", 0.8}, {"h_cg", 1.5}});
  EXPECT_EQ(light.n(), 19);
  EXPECT_TRUE(family.has("m_CC") && family.has("R") && family.has("d"));
}

TEST(ParametricModel, BuildsFromSeveralThreadsAgree) {
  const ParametricModel family = io::load_model_family(test::example("acroboter_planar.yaml"));
  const Eigen::MatrixXd expected = family.scaled({{"m_CC", 1.3}}).mass_matrix();
  std::vector<Eigen::MatrixXd> got(4);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < 20; ++k) got[i] = family.scaled({{"m_CC", 1.3}}).mass_matrix();
    });
  for (auto& t : threads) t.join();
  for (const auto& m : got) EXPECT_EQ(m, expected);
}

TEST(ParametricModel, AModelBuiltInCode) {
  // A pendulum of length L and bob mass m, as a function of both.
  const ParametricModel pendulum({{"L", 1.0}, {"m", 2.0}}, [](const auto& p) {
    ModelBuilder b(2, "pendulum");
    b.add_anchor("O", test::vec({0.0, 0.0}));
    b.add_point("P", {"x", "z"}, p.at("m"));
    b.add_distance("rod", "O", "P", p.at("L"));
    b.set_initial_position("z", -p.at("L"));
    return b.build();
  });
  EXPECT_EQ(pendulum.build().mass_matrix()(0, 0), 2.0);
  EXPECT_EQ(pendulum.scaled({{"m", 1.5}}).mass_matrix()(0, 0), 3.0);
  EXPECT_EQ(pendulum.build({{"L", 0.5}}).initial_positions()[1], -0.5);
  EXPECT_THROW(pendulum.build({{"g", 9.81}}), Error);
  EXPECT_THROW(ParametricModel().build(), Error);
}

TEST(ParametricModel, AVariantOfAnotherFileIsAFamilyToo) {
  // `model: {file: acroboter_spatial.yaml, without: [...], outputs: {...}}`: the variant's
  // family varies the other file's parameters, keeps the variant's inputs and outputs, and every
  // build of it (it once read the variant's own text for the other file's the second time:
  // "a variant of a file that is itself a variant") agrees with the first.
  const std::string file = test::example("acroboter_spatial_section6.yaml");
  const ParametricModel family = io::load_model_family(file);
  const Model nominal = io::load_model_file(file);
  EXPECT_EQ(family.build().mass_matrix(), nominal.mass_matrix());
  EXPECT_EQ(family.build().mass_matrix(), nominal.mass_matrix());  // and again
  const Model heavy = family.scaled({{"m_SU", 1.2}});
  EXPECT_EQ(heavy.l(), nominal.l());  // still without the fans
  EXPECT_EQ(heavy.output_names(), nominal.output_names());
  // the SU's four points carry its mass: a uniform translation of them along x has kinetic
  // energy m_SU v^2 / 2, so the sum of their x block of M is m_SU (5 kg, then 6 kg); the entries
  // of the other coordinates stay
  const auto& c = nominal.coordinate_names();
  auto su = [&](int i) { return std::isdigit(static_cast<unsigned char>(c[i].back())) != 0; };
  double m0 = 0.0, m1 = 0.0;
  for (int i = 0; i < nominal.n(); ++i)
    for (int j = 0; j < nominal.n(); ++j) {
      if (su(i) && su(j) && c[i][0] == 'x' && c[j][0] == 'x') {
        m0 += nominal.mass_matrix()(i, j);
        m1 += heavy.mass_matrix()(i, j);
      }
      if (!su(i) && !su(j)) {
        EXPECT_EQ(heavy.mass_matrix()(i, j), nominal.mass_matrix()(i, j));
      }
    }
  EXPECT_NEAR(m0, 5.0, 1e-12);
  EXPECT_NEAR(m1, 6.0, 1e-12);
}
