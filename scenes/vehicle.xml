<!-- The ego car for MuJoCo 2.2.2: a 4.5 m x 1.8 m, 1500 kg sedan with four independently sprung
     wheels, Ackermann-steered front wheels, rear-wheel drive and brakes on all wheels.

     Frames: the chassis body frame is x forward, y left, z up, with its origin between the four
     wheel centres (0.33 m above flat ground at ride height). The site "imu" is the body frame of
     galio (same axes, on the roof rack); "lidar" and "gnss" mark where the sensors sit and
     "rear_axle" is the reference point of the pure-pursuit steering law.

     Wheels are spheres: a sphere hinged about its axle rolls like a tyre (friction resists side
     slip), and galio gives each sphere one smooth contact with the terrain height field
     (sim/hfield_contact.h). Only the wheel spheres collide (contype 1); everything else has
     contype = conaffinity = 0 so that a step costs four sphere-terrain contacts.

     Suspension: a slide joint per corner. The spring rate gives a 1.4 Hz ride frequency for the
     340 kg corner mass and springref pre-loads it so that the car rests at q = 0 (the corner load
     of 3335 N over 25 kN/m is 0.133 m). Joint damping is integrated implicitly, so it is stable
     at any value; 2500 N s/m is a damping ratio of about 0.43.

     Brakes are the wheels' frictionloss, which the controller sets at run time (Coulomb friction
     holds a parked car, unlike a damper). Its constraint is made nearly hard (impedance 0.9999)
     so that a braked car on a 3 % slope creeps by less than 0.1 mm/s; the world's elliptic
     friction cones with impratio 10 do the same for the tyres. -->
<mujoco model="galio_vehicle">
  <default>
    <default class="car">
      <geom contype="0" conaffinity="0" group="1"/>
      <default class="tyre">
        <!-- Collision spheres are in group 3 (hidden); the cylinders of group 1 are drawn. -->
        <geom type="sphere" size="0.33" contype="1" conaffinity="0" group="3" condim="3"
              friction="1.0 0.005 0.0001" solref="0.015 1" solimp="0.95 0.99 0.002"
              rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="tyre_visual">
        <geom type="cylinder" size="0.33 0.11" zaxis="0 1 0" rgba="0.08 0.08 0.08 1"/>
      </default>
      <default class="suspension">
        <joint type="slide" axis="0 0 1" stiffness="25000" springref="-0.1334" damping="2500"
               limited="true" range="-0.09 0.09" armature="1"/>
      </default>
      <default class="spin">
        <joint type="hinge" axis="0 1 0" damping="0.5" armature="0.2" solreffriction="0.005 1"
               solimpfriction="0.9999 0.9999 0.001"/>
      </default>
      <default class="steer">
        <joint type="hinge" axis="0 0 1" limited="true" range="-0.6109 0.6109" damping="120"
               armature="2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="chassis" childclass="car" pos="0 0 0.33">
      <freejoint name="chassis"/>
      <!-- Sprung mass: 1500 kg less four 35 kg corners; inertia of a mid-size car. -->
      <inertial pos="0 0 0.2" mass="1360" diaginertia="480 2200 2450"/>
      <geom name="body_lower" type="box" pos="0.05 0 0.22" size="2.25 0.9 0.35"
            rgba="0.15 0.35 0.75 1"/>
      <geom name="cabin" type="box" pos="-0.25 0 0.8" size="1.25 0.82 0.25"
            rgba="0.12 0.28 0.62 1"/>
      <geom name="windscreen" type="box" pos="1.05 0 0.75" size="0.08 0.78 0.2"
            rgba="0.55 0.7 0.85 1"/>
      <geom name="sensor_rack" type="box" pos="0.05 0 1.1" size="0.3 0.25 0.05"
            rgba="0.2 0.2 0.2 1"/>
      <geom name="lidar_puck" type="cylinder" pos="0.1 0 1.52" size="0.052 0.036"
            rgba="0.05 0.05 0.05 1"/>
      <geom name="lidar_mast" type="cylinder" pos="0.1 0 1.32" size="0.02 0.17"
            rgba="0.3 0.3 0.3 1"/>

      <site name="imu" pos="0 0 1.02" size="0.03" rgba="1 0.5 0 1"/>
      <site name="gnss" pos="0 0 1.14" size="0.03" rgba="0 1 0 1"/>
      <site name="lidar" pos="0.1 0 1.57" size="0.03" rgba="1 0 0 1"/>
      <site name="rear_axle" pos="-1.35 0 0" size="0.03" rgba="1 1 0 1"/>

      <body name="fl_corner" pos="1.35 0.775 0">
        <joint name="fl_susp" class="suspension"/>
        <inertial pos="0 0 0" mass="14" diaginertia="0.3 0.3 0.3"/>
        <body name="fl_knuckle">
          <joint name="fl_steer" class="steer"/>
          <inertial pos="0 0 0" mass="1" diaginertia="0.05 0.05 0.05"/>
          <body name="fl_wheel">
            <joint name="fl_spin" class="spin"/>
            <inertial pos="0 0 0" mass="20" diaginertia="0.6 1.0 0.6"/>
            <geom name="fl_tyre" class="tyre"/>
            <geom class="tyre_visual"/>
          </body>
        </body>
      </body>
      <body name="fr_corner" pos="1.35 -0.775 0">
        <joint name="fr_susp" class="suspension"/>
        <inertial pos="0 0 0" mass="14" diaginertia="0.3 0.3 0.3"/>
        <body name="fr_knuckle">
          <joint name="fr_steer" class="steer"/>
          <inertial pos="0 0 0" mass="1" diaginertia="0.05 0.05 0.05"/>
          <body name="fr_wheel">
            <joint name="fr_spin" class="spin"/>
            <inertial pos="0 0 0" mass="20" diaginertia="0.6 1.0 0.6"/>
            <geom name="fr_tyre" class="tyre"/>
            <geom class="tyre_visual"/>
          </body>
        </body>
      </body>
      <body name="rl_corner" pos="-1.35 0.775 0">
        <joint name="rl_susp" class="suspension"/>
        <inertial pos="0 0 0" mass="15" diaginertia="0.3 0.3 0.3"/>
        <body name="rl_wheel">
          <joint name="rl_spin" class="spin"/>
          <inertial pos="0 0 0" mass="20" diaginertia="0.6 1.0 0.6"/>
          <geom name="rl_tyre" class="tyre"/>
          <geom class="tyre_visual"/>
        </body>
      </body>
      <body name="rr_corner" pos="-1.35 -0.775 0">
        <joint name="rr_susp" class="suspension"/>
        <inertial pos="0 0 0" mass="15" diaginertia="0.3 0.3 0.3"/>
        <body name="rr_wheel">
          <joint name="rr_spin" class="spin"/>
          <inertial pos="0 0 0" mass="20" diaginertia="0.6 1.0 0.6"/>
          <geom name="rr_tyre" class="tyre"/>
          <geom class="tyre_visual"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Steering servos: wheel angle [rad]; kp with the knuckle's armature gives ~25 rad/s. -->
    <position name="steer_fl" joint="fl_steer" kp="2500" ctrllimited="true"
              ctrlrange="-0.6109 0.6109"/>
    <position name="steer_fr" joint="fr_steer" kp="2500" ctrllimited="true"
              ctrlrange="-0.6109 0.6109"/>
    <!-- Drive torque at each rear wheel [N m]: 1200 N m is about 0.5 g for the whole car. -->
    <motor name="drive_rl" joint="rl_spin" gear="1" ctrllimited="true" ctrlrange="-1200 1200"/>
    <motor name="drive_rr" joint="rr_spin" gear="1" ctrllimited="true" ctrlrange="-1200 1200"/>
  </actuator>
</mujoco>
