// The MuJoCo plant: an independent MuJoCo model of the robot behind the Plant interface.
#include "underact/dynamics/mujoco_plant.hpp"

#include "underact/core/error.hpp"

#ifdef UNDERACT_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <mutex>

#include "underact/core/resource_limits.hpp"
#include "underact/dynamics/simulator.hpp"
#endif

namespace underact {

#ifndef UNDERACT_HAVE_MUJOCO

bool mujoco_available() {
  return false;
}

PlantFactory mujoco_plant_factory(const MujocoPlantSpec&) {
  throw Error(
      "this build of underact has no MuJoCo (install Debian's libmujoco-dev and build again)",
      "plant.mujoco");
}

#else

bool mujoco_available() {
  return true;
}

namespace {

using ModelPtr = std::shared_ptr<const mjModel>;

// The components of a model-space vector (dim 2: x and z; dim 3: x, y, z) among a site's world
// coordinates.
std::vector<int> world_rows(int dim) {
  return dim == 2 ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
}

// The mapped sites and their point maps, stacked: s = o + A q for the sites' model-space
// components s.
struct SiteMap {
  std::vector<int> sites;             // MuJoCo site ids
  std::vector<const PointMap*> maps;  // the underact points
  Eigen::MatrixXd A;                  // rows: dim per site; n columns
  Eigen::VectorXd o;
  Eigen::MatrixXd A_pinv;  // q = A^+ (s - o)
};

int id_of(const mjModel* m, int type, const std::string& name, const std::string& field,
          const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw Error("the MuJoCo model has no " + std::string(what) + " '" + name + "'", field);
  return id;
}

class MujocoPlant final : public Plant {
 public:
  MujocoPlant(const Model& model, const ModelPtr& base, const MujocoPlantSpec& spec,
              const SimulatorSettings& settings)
      : model_(model), substeps_(settings.integrator == Integrator::RK4 ? settings.substeps : 10) {
    // owned from here on: a constructor that throws below frees them too
    model_copy_.reset(mj_copyModel(nullptr, base.get()));
    m_ = model_copy_.get();
    if (!m_) throw Error("MuJoCo could not copy the model", "plant.mujoco.file");
    data_.reset(mj_makeData(m_));
    d_ = data_.get();
    if (!d_) throw Error("MuJoCo could not make the model's data", "plant.mujoco.file");
    const int n = model.n(), dim = model.dim();
    rows_ = world_rows(dim);
    if (m_->nq != m_->nv)
      throw Error(
          "the MuJoCo model has free or ball joints (nq != nv): only hinges and slides are "
          "mapped",
          "plant.mujoco.file");
    // the sites
    for (const auto& [point, site] : spec.points) {
      const PointMap* pm = model.point(point);
      if (!pm) throw Error("not a point of the model", "plant.mujoco.points." + point);
      map_.maps.push_back(pm);
      map_.sites.push_back(id_of(m_, mjOBJ_SITE, site, "plant.mujoco.points." + point, "site"));
    }
    const int rows = dim * static_cast<int>(map_.sites.size());
    map_.A = Eigen::MatrixXd::Zero(rows, n);
    map_.o = Eigen::VectorXd::Zero(rows);
    for (size_t k = 0; k < map_.maps.size(); ++k) {
      map_.A.middleRows(dim * static_cast<Eigen::Index>(k), dim) = map_.maps[k]->matrix(n);
      map_.o.segment(dim * static_cast<Eigen::Index>(k), dim) = map_.maps[k]->offset;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(map_.A);
    if (qr.rank() < n)
      throw Error("the points mapped to sites leave coordinates undetermined (rank " +
                      std::to_string(qr.rank()) + " of n = " + std::to_string(n) + ")",
                  "plant.mujoco.points");
    map_.A_pinv = map_.A.completeOrthogonalDecomposition().pseudoInverse();
    // the inputs: every one mapped
    actuator_.assign(static_cast<size_t>(model.l()), -1);
    for (const auto& [input, act] : spec.inputs) {
      const auto& names = model.input_names();
      const auto at = std::find(names.begin(), names.end(), input);
      if (at == names.end())
        throw Error("not an input of the model", "plant.mujoco.inputs." + input);
      const int id = id_of(m_, mjOBJ_ACTUATOR, act, "plant.mujoco.inputs." + input, "actuator");
      // one actuator per input: a second would overwrite the first's command every period
      for (size_t k = 0; k < actuator_.size(); ++k)
        if (actuator_[k] == id)
          throw Error("actuator '" + act + "' already drives input '" + model.input_names()[k] +
                          "': each input needs an actuator of its own",
                      "plant.mujoco.inputs." + input);
      actuator_[static_cast<size_t>(at - names.begin())] = id;
    }
    for (int k = 0; k < model.l(); ++k)
      if (actuator_[static_cast<size_t>(k)] < 0)
        throw Error(
            "input '" + model.input_names()[static_cast<size_t>(k)] + "' has no MuJoCo actuator",
            "plant.mujoco.inputs");
    // the bodies' masses from the plant model: m = t^T M t, t the coordinates' motion of a uniform
    // translation of the body's points along x
    for (const auto& [body, points] : spec.bodies) {
      const std::string field = "plant.mujoco.bodies." + body;
      const int b = id_of(m_, mjOBJ_BODY, body, field, "body");
      std::vector<const PointMap*> pts;
      for (const std::string& p : points) {
        const PointMap* pm = model.point(p);
        if (!pm) throw Error("'" + p + "' is not a point of the model", field);
        // the point's site (mapped above) must ride on this body: another body's points carry
        // another mass
        const auto k = static_cast<size_t>(std::find(map_.maps.begin(), map_.maps.end(), pm) -
                                           map_.maps.begin());
        if (k == map_.maps.size())
          throw Error("point '" + p + "' has no site (plant.mujoco.points)", field);
        if (const int on = m_->site_bodyid[map_.sites[k]]; on != b) {
          const char* other = mj_id2name(m_, mjOBJ_BODY, on);
          throw Error("point '" + p + "' is on MuJoCo body '" + (other ? other : "(unnamed)") +
                          "' (its site '" + spec.points[k].second + "'), not on '" + body + "'",
                      field);
        }
        if (std::find(pts.begin(), pts.end(), pm) != pts.end())
          throw Error("point '" + p + "' listed twice", field);
        pts.push_back(pm);
      }
      // and every mapped point on the body listed: half of them would carry another mass
      for (size_t k = 0; k < map_.sites.size(); ++k)
        if (m_->site_bodyid[map_.sites[k]] == b &&
            std::find(pts.begin(), pts.end(), map_.maps[k]) == pts.end())
          throw Error("the body carries the site of point '" + spec.points[k].first +
                          "' too: list every point on it",
                      field);
      Eigen::MatrixXd Ab(dim * static_cast<Eigen::Index>(pts.size()), n);
      Eigen::VectorXd ex = Eigen::VectorXd::Zero(Ab.rows());
      for (size_t k = 0; k < pts.size(); ++k) {
        Ab.middleRows(dim * static_cast<Eigen::Index>(k), dim) = pts[k]->matrix(n);
        ex[dim * static_cast<Eigen::Index>(k)] = 1.0;
      }
      const Eigen::VectorXd t = Ab.completeOrthogonalDecomposition().solve(ex);
      const double mass = t.dot(model.mass_matrix() * t);
      if (!(mass > 0.0) || !std::isfinite(mass) || !(m_->body_mass[b] > 0.0))
        throw Error("no mass to carry over to the body", "plant.mujoco.bodies." + body);
      const double ratio = mass / m_->body_mass[b];
      m_->body_mass[b] = mass;
      for (int i = 0; i < 3; ++i) m_->body_inertia[3 * b + i] *= ratio;
    }
    map_forces(model, spec);
    if (!spec.bodies.empty() || !forces_.empty())
      mj_setConst(m_, d_);  // the constants derived from the masses and springs
    q_ = v_ = Eigen::VectorXd::Zero(n);
    s_ = sv_ = Eigen::VectorXd::Zero(rows);
    jac_ = Eigen::Matrix<mjtNum, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Zero(3, m_->nv);
    J_ = Eigen::MatrixXd::Zero(rows, m_->nv);
    refresh();
  }
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  const Model& model() const override { return model_; }
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& v() const override { return v_; }
  double t() const override { return t_; }

  void reset(const VecIn& q, const VecIn& v, double t, bool project) override {
    if (q.size() != model_.n() || v.size() != model_.n())
      throw Error("state has the wrong size (expected n = " + std::to_string(model_.n()) + ")",
                  "initial");
    Eigen::VectorXd qq = q, vv = v;
    if (project) project_onto_constraints(model_, t, qq, vv);
    const Eigen::VectorXd target = map_.o + map_.A * qq, vtarget = map_.A * vv;
    // the joints that put the sites there: Gauss-Newton from where the plant is
    double miss = 0.0;
    for (int it = 0; it < 100; ++it) {
      sites();
      const Eigen::VectorXd r = s_ - target;
      miss = r.cwiseAbs().maxCoeff();
      if (miss <= 1e-13) break;
      const Eigen::VectorXd dq = J_.completeOrthogonalDecomposition().solve(r);
      for (int i = 0; i < m_->nq; ++i) d_->qpos[i] -= dq[i];
    }
    if (!(miss <= 1e-10))
      throw Error("the MuJoCo model cannot take the configuration (its sites miss the points by " +
                      std::to_string(miss) + " m): its geometry is not the model's",
                  "plant.mujoco.points");
    sites();
    spring_references(qq);
    const Eigen::VectorXd w = J_.completeOrthogonalDecomposition().solve(vtarget);
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = w[i];
    for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = 0.0;
    d_->time = t;
    t_ = t;
    refresh();
  }

  Status advance_to(const VecIn& u, double t_next) override {
    if (u.size() != model_.l()) return Status::InvalidArgument;
    if (!u.allFinite() || !std::isfinite(t_next) || !(t_next > t_)) return Status::NonFinite;
    if (model_.slack_input(u) >= 0) return Status::SlackCable;  // a cable cannot push
    for (int k = 0; k < model_.l(); ++k) d_->ctrl[actuator_[static_cast<size_t>(k)]] = u[k];
    m_->opt.timestep = (t_next - t_) / substeps_;
    const int bad = d_->warning[mjWARN_BADQACC].number;
    for (int k = 0; k < substeps_; ++k) mj_step(m_, d_);
    if (d_->warning[mjWARN_BADQACC].number != bad) return Status::NonFinite;  // MuJoCo reset it
    t_ = t_next;
    d_->time = t_next;
    refresh();
    if (!q_.allFinite() || !v_.allFinite()) return Status::NonFinite;
    if (!(q_.cwiseAbs().maxCoeff() <= limits::kMaxPosition) ||
        !(v_.cwiseAbs().maxCoeff() <= limits::kMaxPosition))
      return Status::Diverged;
    return Status::Ok;
  }

 private:
  // A force element mapped onto a MuJoCo joint (its qpos and dof addresses) or tendon.
  struct MappedForce {
    const MeasureForce* element;
    std::string field;
    int joint = -1, tendon = -1;
  };
  // The force elements' laws onto their joints and tendons (plant.mujoco.forces).
  void map_forces(const Model& model, const MujocoPlantSpec& spec) {
    for (const auto& [name, target] : spec.forces) {
      const std::string field = "plant.mujoco.forces." + name;
      const MeasureForce* e = nullptr;
      for (const auto& f : model.forces())
        if (f->name() == name) e = dynamic_cast<const MeasureForce*>(f.get());
      if (!e) throw Error("not a force element of the model", field);
      const ForceLaw& law = e->law();
      if (law.tension_only)
        throw Error(
            "an elastic cable only pulls, and MuJoCo's tendon springs pull and push: "
            "it has no counterpart there (use the library's plant)",
            field);
      MappedForce mf{e, field};
      if ((mf.joint = mj_name2id(m_, mjOBJ_JOINT, target.c_str())) >= 0) {
        const int type = m_->jnt_type[mf.joint];
        if (type != mjJNT_SLIDE && type != mjJNT_HINGE)
          throw Error("MuJoCo joint '" + target + "' is neither a slide nor a hinge", field);
        const int dof = m_->jnt_dofadr[mf.joint];
        m_->jnt_stiffness[mf.joint] = law.stiffness;
        m_->dof_damping[dof] = law.damping;
        m_->dof_frictionloss[dof] = law.coulomb;
      } else if ((mf.tendon = mj_name2id(m_, mjOBJ_TENDON, target.c_str())) >= 0) {
        if (e->measure().angular())
          throw Error("a joint's spring maps onto a MuJoCo hinge, not tendon '" + target + "'",
                      field);
        m_->tendon_stiffness[mf.tendon] = law.stiffness;
        m_->tendon_damping[mf.tendon] = law.damping;
        m_->tendon_frictionloss[mf.tendon] = law.coulomb;
        m_->tendon_lengthspring[mf.tendon] = law.rest;
      } else {
        throw Error("the MuJoCo model has no joint or tendon '" + target + "'", field);
      }
      forces_.push_back(mf);
    }
  }
  // Each mapped joint's spring reference where the element's measure is at its rest, from the
  // configuration q the joints were just set to (MuJoCo measures a joint from its own zero, and
  // may turn it the other way: sigma = ds/dqpos, which must be 1 or -1); a tendon's length
  // checked against the element's measure (it must run between its points). Needs sites() at q.
  void spring_references(const VecIn& q) {
    if (forces_.empty()) return;
    mj_fwdPosition(m_, d_);
    const Eigen::MatrixXd dq = map_.A_pinv * J_;  // dq/dqpos (n x nv)
    Eigen::VectorXd g = Eigen::VectorXd::Zero(q.size());
    for (const MappedForce& f : forces_) {
      const double s = f.element->measure().value(q), rest = f.element->law().rest;
      if (f.joint >= 0) {
        double e = s - rest;
        if (f.element->measure().angular()) e = std::remainder(e, 2.0 * 3.14159265358979323846);
        g.setZero();
        f.element->measure().add_gradient(q, 1.0, g);
        const double sigma = g.dot(dq.col(m_->jnt_dofadr[f.joint]));
        if (!(std::abs(std::abs(sigma) - 1.0) < 1e-6))
          throw Error(
              "the MuJoCo joint does not move the element's measure one for one (ds/dqpos " +
                  std::to_string(sigma) + " at the initial configuration)",
              f.field);
        const int adr = m_->jnt_qposadr[f.joint];
        m_->qpos_spring[adr] = d_->qpos[adr] - (sigma > 0 ? e : -e);
      } else if (std::abs(d_->ten_length[f.tendon] - s) > 1e-9 * std::max(1.0, std::abs(s))) {
        throw Error("MuJoCo tendon's length " + std::to_string(d_->ten_length[f.tendon]) +
                        " m is not the element's " + std::to_string(s) +
                        " m: it does not run between the element's points",
                    f.field);
      }
    }
  }
  // the sites' model-space positions (s_) and their Jacobian by the joints (J_) at d_->qpos
  void sites() {
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    const int dim = static_cast<int>(rows_.size());
    for (size_t k = 0; k < map_.sites.size(); ++k) {
      const int id = map_.sites[k];
      mj_jacSite(m_, d_, jac_.data(), nullptr, id);
      for (int i = 0; i < dim; ++i) {
        const auto r = static_cast<Eigen::Index>(dim * static_cast<int>(k) + i);
        s_[r] = d_->site_xpos[3 * id + rows_[static_cast<size_t>(i)]];
        J_.row(r) = jac_.row(rows_[static_cast<size_t>(i)]);
      }
    }
  }
  // q and q' from the sites
  void refresh() {
    sites();
    const Eigen::Map<const Eigen::VectorXd> qvel(d_->qvel, m_->nv);
    sv_.noalias() = J_ * qvel;
    s_ -= map_.o;
    q_.noalias() = map_.A_pinv * s_;
    v_.noalias() = map_.A_pinv * sv_;
  }

  struct FreeModel {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct FreeData {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  const Model& model_;
  int substeps_;
  std::unique_ptr<mjModel, FreeModel> model_copy_;
  std::unique_ptr<mjData, FreeData> data_;  // after the model: freed first
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  SiteMap map_;
  std::vector<MappedForce> forces_;
  std::vector<int> rows_, actuator_;
  double t_ = 0.0;
  Eigen::VectorXd q_, v_, s_, sv_;
  Eigen::Matrix<mjtNum, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac_;
  Eigen::MatrixXd J_;
};

}  // namespace

PlantFactory mujoco_plant_factory(const MujocoPlantSpec& spec) {
  // MuJoCo's own handlers print (and on an error exit): the library does neither. Its warnings
  // are read from the data's counters (a bad acceleration ends a period with NonFinite). An error
  // (a broken model, its arena exhausted) cannot be gone on from; the handler throws, which ends
  // the process if MuJoCo's C frames cannot pass the exception on, but never silently.
  static std::once_flag handlers;
  std::call_once(handlers, [] {
    mju_user_warning = [](const char*) {};
    mju_user_error = [](const char* msg) { throw Error(std::string("MuJoCo: ") + msg, "plant"); };
  });
  char error[1000] = "";
  mjModel* loaded = mj_loadXML(spec.file.c_str(), nullptr, error, sizeof error);
  if (!loaded)
    throw Error("MuJoCo could not read '" + spec.file + "': " + std::string(error),
                "plant.mujoco.file");
  const ModelPtr base(loaded, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
  return [base, spec](const Model& model, const SimulatorSettings& settings) {
    return std::make_unique<MujocoPlant>(model, base, spec, settings);
  };
}

#endif

}  // namespace underact
