<!--
  puma3_contact: the arm of the `plane` task (robot puma560_3link) for MuJoCo, pressing a tool sphere on a
  plane. Used by benchmarks/bench_sim.py for its `mujoco` row (cost of one RK4 step of a comparable arm with
  one contact, next to the bare Pinocchio RK4 loop); checked by tests/test_benchmarks.py.

  The same arm (fsmc_lab/robots/puma560.py, docs/robots.md#building-the-model): the first three PUMA 560
  links from standard DH (Corke & Armstrong-Helouvry 1994 table), each body placed at the previous link's
  fixed transform Tz(d) Tx(a) Rx(alpha), a hinge about its z axis, and the link's mass, centre of mass and
  principal inertia moved into the joint frame exactly as build_model does; rotor inertia Jm G^2 as joint
  armature; the tool point (the wrist centre, d4 = 0.4318 m along z3) as site "tool". World z is up,
  gravity 9.81 m/s^2. At the plane task's start pose q0 = (1.19371, -0.30923, 0.29938) rad the tool point is
  at (0.30, 0.35, 0.972) m in both models, and M(q) and g(q) agree with Pinocchio's to rounding once
  Pinocchio is given the same link-3 inertia (tests/test_benchmarks.py).

  What differs, and why:
  - Link 1 has no mass in the table; MuJoCo refuses a massless moving body, so it gets 1e-6 kg on its
    joint axis (no torque on any joint) and Ixx = Iyy = Izz/2 (it only turns about z, so only Izz = 0.35
    enters the dynamics).
  - Link 3's table moments (0.066, 0.086, 0.0125) in DH axes are (0.066, 0.0125, 0.086) in the joint frame
    and break the triangle inequality (0.066 + 0.0125 < 0.086), which MuJoCo enforces: Iyy (the moment
    about the forearm's long axis) is raised from 0.0125 to 0.020 kg m^2, the smallest change that passes.
  - Joint friction. Viscous: joint damping = B G^2 link side, the same as the plant. Coulomb: the plant
    uses a smooth, asymmetric tanh(qd / 0.01 rad/s) law; here it is MuJoCo's frictionloss (dry friction
    solved as a soft constraint, one row per joint), set to the symmetric part (Tc+ - Tc-)|G|/2. Both
    creep slowly under a load below the friction level (the plant through the steep tanh near qd = 0,
    MuJoCo through the constraint's softness), at different rates.
  - Contact. The plane task is a penalty spring k_e = 1e4 N/m on the plane x = 0.30 m, without friction
    (f_n = k_e * depth of the tool point). Here: a sphere of radius 0.01 m centred on the tool point and
    a plane geom at x = 0.31 m with its normal towards -x, so the sphere just touches at q0; condim 1
    (frictionless, as the task); MuJoCo's soft contact constraint (solved by its Newton solver, impedance
    solimp at the default) with solref = (-25, -10) in the direct (stiffness, damping) form, chosen so that
    10 N presses the sphere about 0.8 mm in at q0, i.e. an effective stiffness near 1.2e4 N/m. MuJoCo's
    stiffness is mass-normalized, so that figure varies with the pose; the task's spring does not.
  - No joint limits, no actuators (bench_sim applies constant joint torques through qfrc_applied), no
    visual geoms: one sphere-plane pair is the only collision work.

  Per step MuJoCo's RK4 runs its whole forward pipeline four times (kinematics, CRBA and factorization,
  collision, constraint assembly and solve: 3 frictionloss rows + 1 contact row). The bare Pinocchio loop
  it is compared with is four aba calls and the RK4 arithmetic, with no contact and no friction; the
  closed loop (fsmc_lab.simulate) adds the penalty contact, the friction law and the controller.
-->
<mujoco model="puma3_contact">
  <compiler angle="degree" autolimits="true"/>
  <option integrator="RK4" timestep="0.0005" gravity="0 0 -9.81"/>

  <worldbody>
    <geom name="surface" type="plane" pos="0.31 0 0" zaxis="-1 0 0" size="0.5 0.5 0.01"
          condim="1" solref="-25 -10"/>
    <body name="link1">
      <joint name="joint1" type="hinge" axis="0 0 1"
             armature="0.784029968642" damping="5.8018217679508" frictionloss="25.9836065"/>
      <inertial pos="0 0 0" mass="1e-6" diaginertia="0.175 0.175 0.35"/>
      <!-- X_1 = Tz(0.67183) Rx(90 deg) -->
      <body name="link2" pos="0 0 0.67183" axisangle="1 0 0 90">
        <joint name="joint2" type="hinge" axis="0 0 1"
               armature="2.324814845" damping="9.496868641825" frictionloss="10.6197775"/>
        <inertial pos="0.068 0.006 0.2275" mass="17.4" diaginertia="0.13 0.524 0.539"/>
        <!-- X_2 = Tx(0.4318) -->
        <body name="link3" pos="0.4318 0 0">
          <joint name="joint3" type="hinge" axis="0 0 1"
                 armature="0.576873331938" damping="3.9804259903722" frictionloss="6.36419655"/>
          <inertial pos="0 0.07 0.16415" mass="4.8" diaginertia="0.066 0.020 0.086"/>
          <!-- tool point: X_3 = Tz(0.15005) Tx(0.0203) Rx(-90 deg), then d4 = 0.4318 along z3 -->
          <site name="tool" pos="0.0203 0.4318 0.15005"/>
          <geom name="tool" type="sphere" pos="0.0203 0.4318 0.15005" size="0.01" condim="1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
