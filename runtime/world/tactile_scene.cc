#include "runtime/world/tactile_scene.h"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "runtime/core/errors.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "the tactile world needs Bullet's double-precision build (bullet-float64.pc)"
#endif

namespace srl::runtime::tactile {
namespace {

constexpr const char* kStage = "world.tactile";

btVector3 ToBullet(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d FromBullet(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

double TipRadius(const TactileConfig& c) { return 0.5 * c.fingertip_diameter_m; }
// From the tip-sphere centre to the capsule's centre (its body origin).
double TipToCapsuleCentre(const TactileConfig& c) {
  return 0.5 * c.fingertip_length_m - TipRadius(c);
}
double PoleComHeight(const TactileConfig& c) { return 0.5 * c.pole_height_m; }

// Roll axis and the pitch axis after roll: the joint's generalised directions, orthonormal.
btVector3 RollAxis() { return {1.0, 0.0, 0.0}; }
btVector3 PitchAxis(double alpha) { return {0.0, std::cos(alpha), std::sin(alpha)}; }

// Generalised coordinates of the pole body: its axis R e_z gives (alpha, beta); angular
// velocity w = alphadot e_x + betadot R_x(alpha) e_y, so the rates are projections of w.
void ReadPole(const btRigidBody& pole, Eigen::Vector2d& angles, Eigen::Vector2d& rates) {
  const btVector3 axis = pole.getWorldTransform().getBasis().getColumn(2);
  const double beta = std::asin(std::clamp(axis.x(), -1.0, 1.0));
  const double alpha = std::atan2(-axis.y(), axis.z());
  const btVector3 w = pole.getAngularVelocity();
  angles = {alpha, beta};
  rates = {w.dot(RollAxis()), w.dot(PitchAxis(alpha))};
}

// Owns one Bullet world with the pole on its sprung 2-DoF joint and the servoed fingertip.
// Built fresh for every control window, so no solver cache or contact history carries over.
class Scene {
 public:
  Scene(const TactileConfig& config, const SceneState& start, bool hold_pole);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  ~Scene();

  // One substep under the servo target; returns the contact on the fingertip.
  void Step(const btVector3& target, double dt_s, Eigen::Vector3d& force_n,
            Eigen::Vector3d& point_m, double& weight);
  SceneState State() const;

 private:
  void BuildPole(const SceneState& start, bool hold_pole);
  void BuildFinger(const SceneState& start);
  void ApplyJointTorques(double dt_s);
  void ApplyServoForce(const btVector3& target, double dt_s);
  Eigen::Vector3d TipCentre() const;

  const TactileConfig& config_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  btCylinderShapeZ rod_shape_;
  btCylinderShapeZ plate_shape_;
  btCompoundShape pole_shape_;
  btCapsuleShapeZ finger_shape_;
  btEmptyShape empty_shape_;
  std::unique_ptr<btRigidBody> base_;
  std::unique_ptr<btRigidBody> pole_;
  std::unique_ptr<btRigidBody> finger_;
  std::unique_ptr<btGeneric6DofSpring2Constraint> joint_;
  Eigen::Vector2d start_angles_;
  bool hold_pole_;
};

btDefaultCollisionConstructionInfo SmallPools() {
  // Two bodies need a handful of manifolds; Bullet's default pools (4096 each) would be
  // allocated and initialised for every window.
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 16;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return info;
}

Scene::Scene(const TactileConfig& config, const SceneState& start, bool hold_pole)
    : config_(config),
      collision_config_(SmallPools()),
      dispatcher_(&collision_config_),
      world_(&dispatcher_, &broadphase_, &solver_, &collision_config_),
      rod_shape_(btVector3(config.pole_radius_m, config.pole_radius_m,
                           0.5 * (config.pole_height_m - config.top_plate_thickness_m))),
      plate_shape_(btVector3(config.top_plate_radius_m, config.top_plate_radius_m,
                             0.5 * config.top_plate_thickness_m)),
      finger_shape_(TipRadius(config), config.fingertip_length_m - config.fingertip_diameter_m),
      start_angles_(start.angles),
      hold_pole_(hold_pole) {
  world_.setGravity(btVector3(0.0, 0.0, -config.gravity_mps2));
  btContactSolverInfo& info = world_.getSolverInfo();
  // Two friction directions per contact point: with one, a resting finger could slide freely
  // along the second tangent.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_numIterations = config.solver_iterations;
  BuildPole(start, hold_pole);
  BuildFinger(start);
}

Scene::~Scene() {
  if (joint_) world_.removeConstraint(joint_.get());
  if (finger_) world_.removeRigidBody(finger_.get());
  if (pole_) world_.removeRigidBody(pole_.get());
}

void Scene::BuildPole(const SceneState& start, bool hold_pole) {
  const TactileConfig& c = config_;
  // Compound in the pole's centre-of-mass frame: the rod below the plate, the plate on top.
  const double half = 0.5 * c.pole_height_m;
  const double t = c.top_plate_thickness_m;
  pole_shape_.addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.5 * t)),
                            &rod_shape_);
  pole_shape_.addChildShape(
      btTransform(btQuaternion::getIdentity(), btVector3(0, 0, half - 0.5 * t)), &plate_shape_);
  // One uniform rod of length pole_height for the mass distribution.
  const double m = c.pole_mass_kg;
  const double r = c.pole_radius_m;
  const btVector3 inertia(m * c.pole_height_m * c.pole_height_m / 12.0 + m * r * r / 4.0,
                          m * c.pole_height_m * c.pole_height_m / 12.0 + m * r * r / 4.0,
                          m * r * r / 2.0);
  const double alpha = start.angles.x();
  const double beta = start.angles.y();
  const btQuaternion rotation =
      btQuaternion(RollAxis(), alpha) * btQuaternion(btVector3(0, 1, 0), beta);
  const btVector3 com = btMatrix3x3(rotation) * btVector3(0, 0, PoleComHeight(c));
  btRigidBody::btRigidBodyConstructionInfo pole_info(hold_pole ? 0.0 : m, nullptr, &pole_shape_,
                                                     hold_pole ? btVector3(0, 0, 0) : inertia);
  pole_info.m_startWorldTransform = btTransform(rotation, com);
  pole_info.m_friction = c.contact_friction;
  pole_info.m_restitution = 0.0;
  pole_ = std::make_unique<btRigidBody>(pole_info);
  pole_->setActivationState(DISABLE_DEACTIVATION);
  if (!hold_pole) {
    const btVector3 w = start.rates.x() * RollAxis() + start.rates.y() * PitchAxis(alpha);
    pole_->setAngularVelocity(w);
    pole_->setLinearVelocity(w.cross(com));
  }
  world_.addRigidBody(pole_.get());
  if (hold_pole) return;

  // The platform joint: pivot fixed at the origin, roll and pitch free up to the stops, yaw
  // locked; Coulomb friction as a velocity motor with target 0 and bounded torque. The spring
  // and damper are applied as torques in ApplyJointTorques.
  btRigidBody::btRigidBodyConstructionInfo base_info(0.0, nullptr, &empty_shape_);
  base_ = std::make_unique<btRigidBody>(base_info);
  joint_ = std::make_unique<btGeneric6DofSpring2Constraint>(
      *base_, *pole_, btTransform::getIdentity(),
      btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -PoleComHeight(c))), RO_XYZ);
  for (int axis = 0; axis < 3; ++axis) joint_->setLimit(axis, 0.0, 0.0);
  for (int axis = 3; axis < 5; ++axis) {
    joint_->setLimit(axis, -c.max_tilt_rad, c.max_tilt_rad);
    if (c.joint_friction_nm > 0.0) {
      joint_->enableMotor(axis, true);
      joint_->setTargetVelocity(axis, 0.0);
      joint_->setMaxMotorForce(axis, c.joint_friction_nm);
    }
  }
  joint_->setLimit(5, 0.0, 0.0);
  world_.addConstraint(joint_.get(), true);
}

void Scene::BuildFinger(const SceneState& start) {
  const TactileConfig& c = config_;
  btRigidBody::btRigidBodyConstructionInfo info(c.fingertip_mass_kg, nullptr, &finger_shape_,
                                                btVector3(1, 1, 1));
  const btVector3 centre = ToBullet(start.finger_position) + btVector3(0, 0, TipToCapsuleCentre(c));
  info.m_startWorldTransform = btTransform(btQuaternion::getIdentity(), centre);
  info.m_friction = 1.0;  // combined friction is the product: contact_friction
  info.m_restitution = 0.0;
  finger_ = std::make_unique<btRigidBody>(info);
  finger_->setActivationState(DISABLE_DEACTIVATION);
  finger_->setAngularFactor(0.0);  // the arm holds the fingertip's orientation
  finger_->setLinearVelocity(ToBullet(start.finger_velocity));
  // The arm carries the fingertip's weight: the servo sees no gravity.
  finger_->setFlags(finger_->getFlags() | BT_DISABLE_WORLD_GRAVITY);
  finger_->setGravity(btVector3(0, 0, 0));
  world_.addRigidBody(finger_.get());
}

Eigen::Vector3d Scene::TipCentre() const {
  return FromBullet(finger_->getWorldTransform().getOrigin()) -
         Eigen::Vector3d(0, 0, TipToCapsuleCentre(config_));
}

void Scene::ApplyJointTorques(double dt_s) {
  if (hold_pole_) return;
  Eigen::Vector2d angles, rates;
  ReadPole(*pole_, angles, rates);
  const Eigen::Vector2d generalised =
      -config_.spring_nm_per_rad * angles - config_.damping_nms * rates;
  const btVector3 torque = generalised.x() * RollAxis() + generalised.y() * PitchAxis(angles.x());
  pole_->setAngularVelocity(pole_->getAngularVelocity() +
                            pole_->getInvInertiaTensorWorld() * torque * dt_s);
}

// The end-effector servo: a spring-damper per axis toward the target, critically damped with
// the fingertip mass at drive_damping_ratio = 1.
void Scene::ApplyServoForce(const btVector3& target, double dt_s) {
  const TactileConfig& c = config_;
  const double m = c.fingertip_mass_kg;
  const double z = c.drive_damping_ratio;
  const btVector3 k(c.drive_stiffness_lateral_npm, c.drive_stiffness_lateral_npm,
                    c.drive_stiffness_normal_npm);
  const btVector3 d(2.0 * z * std::sqrt(k.x() * m), 2.0 * z * std::sqrt(k.y() * m),
                    2.0 * z * std::sqrt(k.z() * m));
  const btVector3 error = target - ToBullet(TipCentre());
  const btVector3 v = finger_->getLinearVelocity();
  finger_->setLinearVelocity(v + (k * error - d * v) * (dt_s / c.fingertip_mass_kg));
}

void Scene::Step(const btVector3& target, double dt_s, Eigen::Vector3d& force_n,
                 Eigen::Vector3d& point_m, double& weight) {
  // Spring, damper and servo act as velocity changes before the substep (explicit Euler):
  // Bullet's contact and friction rows ignore external torques when they compute the
  // relative velocity, so a torque applied with applyTorque would creep through the friction.
  ApplyServoForce(target, dt_s);
  ApplyJointTorques(dt_s);
  world_.stepSimulation(dt_s, 0, dt_s);  // maxSubSteps = 0: exactly one step of dt_s
  force_n.setZero();
  point_m.setZero();
  weight = 0.0;
  const Eigen::Vector3d tip = TipCentre();
  for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher_.getManifoldByIndexInternal(i);
    const bool finger_is_a = manifold->getBody0() == finger_.get();
    if (!finger_is_a && manifold->getBody1() != finger_.get()) continue;
    // Impulses act on body A along the normal on B and the friction directions.
    const double sign = finger_is_a ? 1.0 : -1.0;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      const btVector3 impulse = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      force_n += sign * FromBullet(impulse) / dt_s;
      const double w = std::abs(pt.m_appliedImpulse);
      const btVector3& on_finger =
          finger_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
      point_m += w * (FromBullet(on_finger) - tip);
      weight += w;
    }
  }
}

SceneState Scene::State() const {
  SceneState state;
  if (hold_pole_) {
    state.angles = start_angles_;
  } else {
    ReadPole(*pole_, state.angles, state.rates);
  }
  state.finger_position = TipCentre();
  state.finger_velocity = FromBullet(finger_->getLinearVelocity());
  return state;
}

bool AllFinite(const SceneState& s) {
  return s.angles.allFinite() && s.rates.allFinite() && s.finger_position.allFinite() &&
         s.finger_velocity.allFinite();
}

}  // namespace

double DriveTargetHeight(const TactileConfig& config) {
  return config.pole_height_m + TipRadius(config) -
         config.preload_n / config.drive_stiffness_normal_npm;
}

Eigen::Vector3d PoleAxis(double alpha, double beta) {
  return {std::sin(beta), -std::sin(alpha) * std::cos(beta), std::cos(alpha) * std::cos(beta)};
}

Eigen::Vector3d RestingFingerPosition(const TactileConfig& config, double alpha, double beta) {
  return (config.pole_height_m + TipRadius(config)) * PoleAxis(alpha, beta);
}

Eigen::Vector2d HoldingTarget(const TactileConfig& config, double alpha, double beta,
                              const Eigen::Vector3d& finger_position) {
  const TactileConfig& c = config;
  const Eigen::Vector3d axis = PoleAxis(alpha, beta);
  const Eigen::Vector3d contact = c.pole_height_m * axis;
  const Eigen::Vector3d com = PoleComHeight(c) * axis;
  const Eigen::Vector3d joint_axes[2] = {Eigen::Vector3d::UnitX(),
                                         Eigen::Vector3d(0, std::cos(alpha), std::sin(alpha))};
  // Vertical push of the servo on the pole (positive down) at the finger's height.
  const double push_n = c.drive_stiffness_normal_npm * (finger_position.z() - DriveTargetHeight(c));
  const Eigen::Vector3d fixed_torque =
      contact.cross(Eigen::Vector3d(0, 0, -push_n)) +
      com.cross(Eigen::Vector3d(0, 0, -c.pole_mass_kg * c.gravity_mps2));
  Eigen::Matrix2d m;
  Eigen::Vector2d rhs;
  const Eigen::Vector2d angles(alpha, beta);
  for (int i = 0; i < 2; ++i) {
    m(i, 0) = contact.cross(Eigen::Vector3d::UnitX()).dot(joint_axes[i]);
    m(i, 1) = contact.cross(Eigen::Vector3d::UnitY()).dot(joint_axes[i]);
    rhs(i) = c.spring_nm_per_rad * angles(i) - fixed_torque.dot(joint_axes[i]);
  }
  const Eigen::Vector2d push_xy = m.partialPivLu().solve(rhs);
  return finger_position.head<2>() + push_xy / c.drive_stiffness_lateral_npm;
}

WindowResult SimulateWindow(const TactileConfig& config, const SceneState& start,
                            const Eigen::Vector2d& target_xy, bool hold_pole) {
  const int substeps = config.substeps_per_window();
  const int samples = config.samples_per_window;
  const double dt_s = config.control_window_s / substeps;
  const btVector3 target(target_xy.x(), target_xy.y(), DriveTargetHeight(config));

  WindowResult result;
  result.samples.assign(static_cast<size_t>(samples), ContactSample{});
  std::vector<int> counts(static_cast<size_t>(samples), 0);
  std::vector<double> weights(static_cast<size_t>(samples), 0.0);
  Scene scene(config, start, hold_pole);
  Eigen::Vector3d force, point;
  double weight = 0.0;
  for (int j = 0; j < substeps; ++j) {
    scene.Step(target, dt_s, force, point, weight);
    const size_t k = static_cast<size_t>((static_cast<long>(j) * samples) / substeps);
    result.samples[k].force_n += force;
    result.samples[k].point_m += point;
    counts[k] += 1;
    weights[k] += weight;
  }
  for (size_t k = 0; k < result.samples.size(); ++k) {
    result.samples[k].force_n /= counts[k];
    if (weights[k] > 0.0) {
      result.samples[k].point_m /= weights[k];
    } else {
      result.samples[k].point_m.setZero();
    }
  }
  result.end = scene.State();
  if (!AllFinite(result.end)) {
    std::ostringstream text;
    text.precision(17);
    text << "non-finite physics state after a control window from (alpha, beta) = ("
         << start.angles.x() << ", " << start.angles.y() << ") rad, finger at ("
         << start.finger_position.transpose() << ") m, target (" << target_xy.transpose() << ") m";
    throw NumericalError(kStage, text.str());
  }
  return result;
}

}  // namespace srl::runtime::tactile
