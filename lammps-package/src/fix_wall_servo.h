// fix ID group wall/servo FACE SIGMA [keywords]: a stress-controlled planar wall.
//
// A frictionless Hertz wall on one box face pushes on the particles of the group and moves
// along the face normal so that the measured normal stress (total wall force over the
// current face area) follows SIGMA (Pa, > 0 compressive). The servo is a per-step
// proportional controller whose gain is tied to the current contact stiffness of the wall,
// so the stress error shrinks by the factor (1 - alpha) per step as seen by the wall
// contacts, whatever the particles' Young's modulus (with follow yes also while the contacts
// move: no lag behind a moving sample). See doc/fix_wall_servo.md.
#ifndef CFDDEM_FIX_WALL_SERVO_H
#define CFDDEM_FIX_WALL_SERVO_H

#include "fix.h"
#include "gran_laws/normal.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixWallServo : public Fix {
 public:
  FixWallServo(class LAMMPS *, int, char **);
  ~FixWallServo() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  int modify_param(int, char **) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // Read by other wall/servo fixes to find the current face area.
  int axis() const { return axis_; }
  int side() const { return side_; }
  double position() const { return position_; }
  std::string face() const;

 private:
  enum AreaMode { AREA_AUTO, AREA_BOX, AREA_FIXED };

  int axis_;    // 0, 1, 2 for x, y, z
  int side_;    // -1 for a lo face (particles at larger coordinate), +1 for hi

  double sigma_target_;    // Pa, when constant
  std::string sigma_varname_;
  int sigma_var_;    // index of the equal-style variable, -1 if constant

  double particle_E_, particle_nu_;    // Pa, -
  double wall_E_, wall_nu_;            // Pa, -
  double estar_;                       // Pa, effective contact modulus
  cfddem::gran::NormalLaw normal_;     // Hertz of particle and wall (gran_laws/normal.h)
  std::string particle_text_, wall_text_;    // the keywords as given, for messages
  double damping_;                     // eta_n0 of viscoelastic normal damping, 1/(m s); tsuji: eta(e)
  bool tsuji_ = false;                 // damping tsuji e (restitution coefficient restitution_)
  double restitution_ = 0.0;

  double alpha_;    // servo relaxation factor per step, 0 < alpha <= 1
  double gain_;     // m/(s Pa), > 0 fixes the gain; <= 0 means tied to contact stiffness
  double vmax_;     // m/s, max wall speed; <= 0 means 0.002 rmin/dt at init
  double vmax_used_;
  double vmax_logged_ = 0.0;    // vmax auto last written to the log
  bool hold_;
  bool follow_ = false;    // follow yes: gain auto takes its contacts' motion into account

  AreaMode area_mode_;
  double area_fixed_;    // m^2

  double position_;    // m, wall coordinate along axis_
  double velocity_;    // m/s, inward positive
  // A velocity has been chosen (by a force evaluation, or read from a restart file): the setup
  // of a later run keeps it, so that split and restarted runs move the wall as one run.
  bool velocity_chosen_ = false;
  bool position_given_ = false;    // `position X` given (a restart overrides it)

  // The wall/servo fixes on the opposite face of the same axis whose groups share atoms with
  // this one, each with the smallest gap allowed (m): the smallest radius of the particles of
  // both groups. Found in init(); checked in setup() and every step.
  struct OppositeWall {
    FixWallServo *fix;
    double min_gap;
  };
  std::vector<OppositeWall> opposite_;
  double rmin_ = 0.0;    // m, smallest radius > 0 in the group (0: none)
  bool gain_warned_ = false;
  double dt_warned_ = 0.0;    // s, time step at which init() last gave its warnings
  bool far_face_warned_ = false;
  bool damping_warned_ = false;

  // Results of the last force evaluation (global over ranks).
  double force_;        // N, total normal force on the particles (>= 0)
  double stiffness_;    // N/m, sum of the contact tangent stiffnesses
  double damping_sum_;  // kg/s, sum of the contact damping coefficients
  double stiff_speed_ = 0.0;    // N/s, sum of k_i v_i over the contacts (v_i along the normal; follow yes)
  double damp_speed_ = 0.0;     // N, sum of c_i v_i over the contacts (follow yes)
  // sum c_i v_i of the previous force evaluation in a run (follow yes: the predicted change of
  // the damping force); valid once there was one
  double damp_speed_prev_ = 0.0;
  bool damp_speed_prev_valid_ = false;
  double ncontact_;
  double nbehind_;    // particles of the group whose centre is on the outer side of the wall
  double noverdamped_;    // contacts whose damping coefficient c has c dt > m
  double area_;      // m^2
  double stress_;    // Pa
  double target_;    // Pa

  // The local atoms that can reach the wall before the next neighbor list build: those whose
  // surface was within one skin of the wall when near_ was made (the atoms move at most half a
  // skin between builds, and near_ is made again once the wall has moved half a skin, at every
  // build and at every setup). The force loop visits only these, in atom order, as it would
  // visit all. Off (every atom, each step) when the neighbor lists are not built on distance
  // (neigh_modify check no) or a fix adapt may change radii within a run.
  std::vector<int> near_;
  bool near_enabled_ = false;
  bool near_valid_ = false;
  bigint near_build_ = -1;         // neighbor->lastcall when near_ was made
  double near_position_ = 0.0;     // m, the wall position then
  void refresh_near();

  double current_target();
  double current_area();
  void compute_wall_forces();
  template <int DAMPING> void compute_wall_forces();
  void find_other_walls();
  void check_opposite_gap(bool at_setup);
  // Critical time step of the wall contact (Rayleigh estimate, smallest particle; 0: no
  // particle with radius and mass > 0); check_time_step warns or stops against dt_contact_.
  double contact_time_step();
  void check_time_step();
  double dt_contact_ = 0.0;    // s
  void check_fixed_gain();
  void check_nothing_behind(bool at_setup);
  void check_damping_step();
  void update_velocity();
  void remember_damped_speed();
  [[noreturn]] void bad_value(const std::string &keyword, const std::string &value,
                              const std::string &accepted);
  double parse_number(const std::string &keyword, const char *value,
                      const std::string &accepted);
};

}    // namespace LAMMPS_NS

#endif
