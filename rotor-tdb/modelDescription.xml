<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="RotorTdb"
  guid="{7c62ea2d-a301-4571-b25a-df9839c1063d}"
  description="Horizontal rigid rotor dropping onto its touchdown bearing: coupled 3-DOF rotor with unbalance, Hertz contact with hysteretic damping, regularised friction, TDB inner race, support and a lumped thermal model"
  version="0.1.0"
  author="touchdown"
  license="MIT OR Apache-2.0"
  generationTool="touchdown fmu-export"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="RotorTdb"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="1/K"><BaseUnit K="-1"/></Unit>
    <Unit name="J/K"><BaseUnit kg="1" m="2" s="-2" K="-1"/></Unit>
    <Unit name="K"><BaseUnit K="1"/></Unit>
    <Unit name="N.m.s"><BaseUnit kg="1" m="2" s="-1"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="W/K"><BaseUnit kg="1" m="2" s="-3" K="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Contact onsets and changes of the orbit truth"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Steps the integrator cannot complete"/>
    <Category name="logStatusError" description="Errors (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors (always logged)"/>
    <Category name="logAll" description="Everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-5" stepSize="1e-4"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="amb_force_x" valueReference="0" causality="input" variability="continuous" description="Horizontal force of the magnetic bearing on the rotor; 0 when the AMB has failed">
      <Real start="0" unit="N"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="amb_force_y" valueReference="1" causality="input" variability="continuous" description="Vertical force (up) of the magnetic bearing on the rotor; 0 when the AMB has failed">
      <Real start="0" unit="N"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="x" valueReference="100" causality="output" variability="continuous" description="Horizontal displacement the sensor reads: sensor_offset_x + sensor_gain_x (x_true + runout_x) + the optional Gaussian sensor noise; x_true at the default sensor parameters without noise">
      <Real unit="m"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="y" valueReference="101" causality="output" variability="continuous" description="Vertical displacement (up) the sensor reads: sensor_offset_y + sensor_gain_y (y_true + runout_y) + noise, as x">
      <Real unit="m"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="x_true" valueReference="102" causality="output" variability="continuous" description="True horizontal displacement of the rotor centre relative to the nominal TDB centre (no noise, offset, gain or runout)">
      <Real unit="m"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="y_true" valueReference="103" causality="output" variability="continuous" description="True vertical displacement (up) of the rotor centre, as x_true">
      <Real unit="m"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="vx" valueReference="104" causality="output" variability="continuous" description="Horizontal velocity of the rotor centre">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="vy" valueReference="105" causality="output" variability="continuous" description="Vertical velocity of the rotor centre">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="speed" valueReference="106" causality="output" variability="continuous" description="Rotor spin speed">
      <Real unit="rad/s"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="rotor_angle" valueReference="107" causality="output" variability="continuous" description="Rotor angle (direction of the unbalance from +x)">
      <Real unit="rad"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="inner_race_speed" valueReference="108" causality="output" variability="continuous" description="Speed of the TDB inner race">
      <Real unit="rad/s"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="contact_force" valueReference="109" causality="output" variability="continuous" description="Normal contact force between journal and inner race (never negative)">
      <Real unit="N"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="friction_force" valueReference="110" causality="output" variability="continuous" description="Friction force at the contact, signed like the slip velocity">
      <Real unit="N"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="slip_velocity" valueReference="111" causality="output" variability="continuous" description="Slip velocity at the contact">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="contact_angle" valueReference="112" causality="output" variability="continuous" description="Contact angle atan2(y, x) of the rotor centre relative to the race centre">
      <Real unit="rad"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="tdb_temperature" valueReference="113" causality="output" variability="continuous" description="Temperature of the TDB inner race">
      <Real unit="K"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="rotor_temperature" valueReference="114" causality="output" variability="continuous" description="Temperature of the rotor sleeve">
      <Real unit="K"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="effective_clearance" valueReference="115" causality="output" variability="continuous" description="Radial clearance of the worn bore (clearance + clearance_wear) after thermal growth">
      <Real unit="m"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="in_contact" valueReference="116" causality="output" variability="discrete" description="Whether the journal touches the inner race">
      <Boolean/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="orbit_truth" valueReference="117" causality="output" variability="discrete" description="Orbit response decided from the plant's own contact physics over the trailing truth window: 0 none, 1 combined rub and bouncing, 2 pendulum vibration, 3 full rub">
      <Integer/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="tdb_x" valueReference="118" causality="output" variability="continuous" description="Horizontal displacement of the TDB housing on its support">
      <Real unit="m"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="tdb_y" valueReference="119" causality="output" variability="continuous" description="Vertical displacement of the TDB housing on its support">
      <Real unit="m"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="penetration" valueReference="120" causality="output" variability="continuous" description="Contact penetration (negative: gap)">
      <Real unit="m"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="friction_power" valueReference="121" causality="output" variability="continuous" description="Frictional power at the contact">
      <Real unit="W"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="contact_duty" valueReference="122" causality="output" variability="continuous" description="Fraction of the truth window spent in contact">
      <Real unit="1"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="contact_angle_span" valueReference="123" causality="output" variability="continuous" description="Span of the unwrapped contact angle over the truth window">
      <Real unit="rad"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="contact_angle_travel" valueReference="124" causality="output" variability="continuous" description="Net travel of the contact angle over the truth window (negative: backward whirl)">
      <Real unit="rad"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="rotor_mass" valueReference="1000" causality="parameter" variability="fixed" description="Rotor mass m_r.">
      <Real start="10.0" min="0.01" max="1e5" unit="kg"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="rotor_polar_inertia" valueReference="1001" causality="parameter" variability="fixed" description="Polar moment of inertia about the centre of mass J_c.">
      <Real start="0.02" min="1e-9" max="1e4" unit="kg.m2"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="journal_radius" valueReference="1002" causality="parameter" variability="fixed" description="Journal (rotor sleeve) radius r at the TDB.">
      <Real start="0.025" min="1e-3" max="1" unit="m"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="clearance" valueReference="1003" causality="parameter" variability="fixed" description="Nominal radial clearance c between journal and TDB inner race bore at ambient temperature; the worn bore has clearance + clearance_wear. The OrbitIdentifier has its own clearance parameter.">
      <Real start="0.00025" min="1e-5" max="5e-3" unit="m"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="unbalance" valueReference="1004" causality="parameter" variability="fixed" description="Mass unbalance eccentricity e (centre of mass from geometric centre).">
      <Real start="1e-06" min="0" max="1e-3" unit="m"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="gravity" valueReference="1005" causality="parameter" variability="fixed" description="Gravitational acceleration g, acting in −y.">
      <Real start="9.81" min="0" max="100" unit="m/s2"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="initial_speed" valueReference="1006" causality="parameter" variability="fixed" description="Spin speed at t = 0.">
      <Real start="1256.6370614359173" min="0" max="1e5" unit="rad/s"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="constant_speed" valueReference="1007" causality="parameter" variability="fixed" description="false: the rotor coasts down (spin is a free degree of freedom, slowed by friction and windage). true: a drive holds the spin at initial_speed (θ̈ = 0, the drive supplies whatever torque that takes).">
      <Boolean start="false"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="rotor_drag_coefficient" valueReference="1008" causality="parameter" variability="fixed" description="Viscous windage/drag torque coefficient on the rotor spin.">
      <Real start="1e-05" min="0" max="10" unit="N.m.s"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="initial_rotor_angle" valueReference="1009" causality="parameter" variability="fixed" description="Rotor angle θ_r at t = 0 (direction of the unbalance from +x).">
      <Real start="0.0" min="-1e3" max="1e3" unit="rad"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="initial_x" valueReference="1010" causality="parameter" variability="fixed" description="Rotor centre x at t = 0, relative to the TDB centre, |(x, y)| less than clearance + clearance_wear.">
      <Real start="0.0" min="-5e-3" max="5e-3" unit="m"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="initial_y" valueReference="1011" causality="parameter" variability="fixed" description="Rotor centre y (vertical, up) at t = 0.">
      <Real start="0.0" min="-5e-3" max="5e-3" unit="m"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="initial_vx" valueReference="1012" causality="parameter" variability="fixed" description="Rotor centre x velocity at t = 0.">
      <Real start="0.0" min="-10" max="10" unit="m/s"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="initial_vy" valueReference="1013" causality="parameter" variability="fixed" description="Rotor centre y velocity at t = 0.">
      <Real start="0.0" min="-10" max="10" unit="m/s"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="contact_stiffness" valueReference="1014" causality="parameter" variability="fixed" description="Hertz contact stiffness K of the journal–race contact, F = K δ^n.">
      <Real start="20000000000.0" min="1e4" max="1e14"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="contact_exponent" valueReference="1015" causality="parameter" variability="fixed" description="Hertz exponent n. 1.5 for a ball bearing, about 10/9 for a roller.">
      <Real start="1.5" min="1" max="2" unit="1"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="restitution" valueReference="1016" causality="parameter" variability="fixed" description="Coefficient of restitution c_r of the Hunt–Crossley hysteretic damping. 1 is an elastic contact.">
      <Real start="0.5" min="0.3" max="1" unit="1"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="min_impact_velocity" valueReference="1017" causality="parameter" variability="fixed" description="Lower bound on the impact velocity δ̇₀ used by the Hunt–Crossley law: keeps grazing and permanent contacts from getting unbounded damping.">
      <Real start="0.05" min="1e-5" max="10" unit="m/s"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="friction_coefficient" valueReference="1018" causality="parameter" variability="fixed" description="Kinetic (Coulomb) friction coefficient μ_k between journal and race.">
      <Real start="0.1" min="0" max="2" unit="1"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="stribeck_ratio" valueReference="1019" causality="parameter" variability="fixed" description="Static-to-kinetic friction ratio μ_s/μ_k of the Stribeck curve.">
      <Real start="1.0" min="1" max="5" unit="1"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="stribeck_velocity" valueReference="1020" causality="parameter" variability="fixed" description="Stribeck velocity v_s.">
      <Real start="0.1" min="1e-4" max="100" unit="m/s"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="friction_regularization_velocity" valueReference="1021" causality="parameter" variability="fixed" description="Regularisation velocity v₀ of tanh(v_slip/v₀).">
      <Real start="0.05" min="1e-5" max="1" unit="m/s"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="friction_temperature_coefficient" valueReference="1022" causality="parameter" variability="fixed" description="Linear temperature dependence of μ: μ(T) = μ (1 + k (T_race − T_amb)), clamped to ≥ 0.">
      <Real start="0.0" min="-0.1" max="0.1" unit="1/K"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="race_inertia" valueReference="1023" causality="parameter" variability="fixed" description="Inner race polar moment of inertia J_i (race plus the share of balls and cage).">
      <Real start="2e-05" min="1e-7" max="10" unit="kg.m2"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="race_viscous_drag" valueReference="1024" causality="parameter" variability="fixed" description="Viscous drag coefficient on the inner race c_d.">
      <Real start="2e-06" min="0" max="1" unit="N.m.s"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="race_load_drag_coefficient" valueReference="1025" causality="parameter" variability="fixed" description="Load-dependent drag coefficient μ_b of the rolling elements: drag torque μ_b F_n d_m/2.">
      <Real start="0.002" min="0" max="0.1" unit="1"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="race_pitch_diameter" valueReference="1026" causality="parameter" variability="fixed" description="Pitch diameter d_m of the TDB rolling elements.">
      <Real start="0.038" min="1e-3" max="2" unit="m"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="initial_race_speed" valueReference="1027" causality="parameter" variability="fixed" description="Inner race speed at t = 0.">
      <Real start="0.0" min="-1e5" max="1e5" unit="rad/s"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="race_seized" valueReference="1028" causality="parameter" variability="fixed" description="true: the inner race is seized (locked) from the start.">
      <Boolean start="false"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="race_seize_time" valueReference="1029" causality="parameter" variability="fixed" description="Time at which the inner race seizes and stays locked; negative means never.">
      <Real start="-1.0" unit="s"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="rigid_support" valueReference="1030" causality="parameter" variability="fixed" description="true: the TDB is held rigidly (no support compliance, the housing DOF are frozen).">
      <Boolean start="false"/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="tdb_mass" valueReference="1031" causality="parameter" variability="fixed" description="Effective mass of the TDB with its cartridge/housing moving on the support.">
      <Real start="2.0" min="1e-3" max="1e5" unit="kg"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="support_stiffness" valueReference="1032" causality="parameter" variability="fixed" description="Support (housing) stiffness k_s, in series with the contact.">
      <Real start="100000000.0" min="1e4" max="1e10" unit="N/m"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="support_damping" valueReference="1033" causality="parameter" variability="fixed" description="Support (housing/damper) damping c_s.">
      <Real start="2000.0" min="0" max="1e7" unit="N.s/m"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="ambient_temperature" valueReference="1034" causality="parameter" variability="fixed" description="Ambient and housing temperature T_amb. It is also the temperature at which clearance is given.">
      <Real start="293.15" min="1" max="2000" unit="K"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="initial_race_temperature" valueReference="1035" causality="parameter" variability="fixed" description="Inner race temperature at t = 0.">
      <Real start="293.15" min="1" max="2000" unit="K"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="initial_rotor_temperature" valueReference="1036" causality="parameter" variability="fixed" description="Rotor sleeve temperature at t = 0.">
      <Real start="293.15" min="1" max="2000" unit="K"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="race_heat_capacity" valueReference="1037" causality="parameter" variability="fixed" description="Heat capacity of the inner race node C_i.">
      <Real start="25.0" min="1e-3" max="1e7" unit="J/K"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="rotor_heat_capacity" valueReference="1038" causality="parameter" variability="fixed" description="Heat capacity of the rotor sleeve node C_r.">
      <Real start="150.0" min="1e-3" max="1e7" unit="J/K"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="heat_partition" valueReference="1039" causality="parameter" variability="fixed" description="Share β of the frictional heat that flows into the race (the rest into the rotor sleeve).">
      <Real start="0.5" min="0" max="1" unit="1"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="race_housing_conductance" valueReference="1040" causality="parameter" variability="fixed" description="Conductance from the race to the housing (held at T_amb).">
      <Real start="1.0" min="0" max="1e5" unit="W/K"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="race_convection_conductance" valueReference="1041" causality="parameter" variability="fixed" description="Convective conductance hA from the race to ambient.">
      <Real start="0.05" min="0" max="1e5" unit="W/K"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="rotor_convection_conductance" valueReference="1042" causality="parameter" variability="fixed" description="Convective (plus shaft conduction) conductance from the rotor sleeve to ambient.">
      <Real start="0.5" min="0" max="1e5" unit="W/K"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="thermal_growth" valueReference="1043" causality="parameter" variability="fixed" description="true: thermal growth of race and rotor shrinks the clearance.">
      <Boolean start="true"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="race_expansion_coefficient" valueReference="1044" causality="parameter" variability="fixed" description="Linear expansion coefficient of the race.">
      <Real start="1.2e-05" min="0" max="1e-4" unit="1/K"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="rotor_expansion_coefficient" valueReference="1045" causality="parameter" variability="fixed" description="Linear expansion coefficient of the rotor sleeve.">
      <Real start="1.2e-05" min="0" max="1e-4" unit="1/K"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="race_wall_thickness" valueReference="1046" causality="parameter" variability="fixed" description="Radial wall thickness of the inner race: a constrained hot race grows inward by α_i w_i ΔT_i.">
      <Real start="0.005" min="0" max="0.5" unit="m"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="rel_tol" valueReference="1047" causality="parameter" variability="fixed" description="Relative tolerance of the integrator's error control (the Dormand–Prince 5(4) pair, and where the slip is stiff the additive 4(3) pair).">
      <Real start="1e-05" min="1e-12" max="1e-2" unit="1"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="abs_tol" valueReference="1048" causality="parameter" variability="fixed" description="Absolute tolerance on displacements; velocities, angles and temperatures get tolerances scaled from it .">
      <Real start="1e-08" min="1e-15" max="1e-5" unit="m"/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="max_step" valueReference="1049" causality="parameter" variability="fixed" description="Largest integrator step.">
      <Real start="0.001" min="1e-7" max="0.1" unit="s"/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="min_step" valueReference="1050" causality="parameter" variability="fixed" description="Smallest integrator step before a communication step fails.">
      <Real start="1e-12" min="1e-16" max="1e-6" unit="s"/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="max_steps_per_communication_step" valueReference="1051" causality="parameter" variability="fixed" description="Most integrator steps (accepted plus rejected) in one communication step; a step that needs more stops with fmi2Error, saying where, at which step size and which part of the state limits the step.">
      <Integer start="200000" min="1" max="2147483647"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="truth_window" valueReference="1052" causality="parameter" variability="fixed" description="Length of the trailing window over which orbit_truth is decided.">
      <Real start="0.1" min="1e-3" max="10" unit="s"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="truth_duty_threshold" valueReference="1053" causality="parameter" variability="fixed" description="Contact duty (fraction of the window in contact) at and above which the contact counts as permanent (pendulum or full rub); below it, with some contact, the response is rub and bouncing.">
      <Real start="0.9" min="0" max="1" unit="1"/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="truth_whirl_turns" valueReference="1054" causality="parameter" variability="fixed" description="Span of the unwrapped contact angle within the window, in turns, at and above which a permanent contact is full rub rather than pendulum vibration.">
      <Real start="1.0" min="0" max="100" unit="1"/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="sensor_noise_std" valueReference="1055" causality="parameter" variability="fixed" description="Standard deviation of the Gaussian noise added to the x, y outputs.">
      <Real start="0.0" min="0" max="1e-2" unit="m"/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="noise_seed" valueReference="1056" causality="parameter" variability="fixed" description="Seed of the deterministic noise generator; same seed, same noise.">
      <Integer start="1"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="clearance_wear" valueReference="1057" causality="parameter" variability="fixed" description="Wear of the TDB, added to the radial clearance: the bore the rotor meets (contact, effective_clearance, orbit_truth, the initial-position check) has radial clearance clearance + clearance_wear, while clearance stays the nominal value to give the OrbitIdentifier.">
      <Real start="0.0" min="0" max="1e-3" unit="m"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="sensor_offset_x" valueReference="1058" causality="parameter" variability="fixed" description="Zero offset of the x displacement sensor (the sensors are zeroed on the AMB's magnetic centre, not the TDB centre): x = sensor_offset_x + sensor_gain_x (x_true + runout_x) + noise_x.">
      <Real start="0.0" min="-5e-3" max="5e-3" unit="m"/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="sensor_offset_y" valueReference="1059" causality="parameter" variability="fixed" description="Zero offset of the y displacement sensor, as sensor_offset_x.">
      <Real start="0.0" min="-5e-3" max="5e-3" unit="m"/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="sensor_gain_x" valueReference="1060" causality="parameter" variability="fixed" description="Sensitivity of the x displacement sensor; 1 reads true metres.">
      <Real start="1.0" min="0.5" max="2" unit="1"/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="sensor_gain_y" valueReference="1061" causality="parameter" variability="fixed" description="Sensitivity of the y displacement sensor; 1 reads true metres.">
      <Real start="1.0" min="0.5" max="2" unit="1"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="sensor_runout" valueReference="1062" causality="parameter" variability="fixed" description="Runout (electrical and mechanical) of the sensor target: a line at the spin frequency turning with the rotor, runout vector sensor_runout (cos(θ_r + sensor_runout_phase), sin(θ_r + sensor_runout_phase)) added to the true displacement before the gain.">
      <Real start="0.0" min="0" max="1e-3" unit="m"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="sensor_runout_phase" valueReference="1063" causality="parameter" variability="fixed" description="Phase of the sensor runout relative to the rotor angle θ_r.">
      <Real start="0.0" min="-1e3" max="1e3" unit="rad"/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="dense_output" valueReference="1064" causality="parameter" variability="fixed" description="true: the integrator keeps its own step across communication points while amb_force_x and amb_force_y stay the same, and a point inside a step is read from the step's Dormand–Prince continuous extension (within the integrator tolerance of stepping to it); false: every communication point ends an integrator step.">
      <Boolean start="true"/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="support_travel" valueReference="1065" causality="parameter" variability="fixed" description="Radial travel of the TDB housing on its support at which it meets its stop (the radial gap of the cartridge's damper rings in the housing bore). Beyond it the stop pushes back with support_stop_stiffness and support_stop_damping, and model_validity reports bit 2.">
      <Real start="1.5e-4" min="1e-6" max="1" unit="m"/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="support_stop_stiffness" valueReference="1066" causality="parameter" variability="fixed" description="Stiffness of the housing's stop, acting on the travel beyond support_travel.">
      <Real start="2e9" min="1e4" max="1e12" unit="N/m"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="support_stop_damping" valueReference="1067" causality="parameter" variability="fixed" description="Damping of the housing's stop, ramped in over the first 1 % of support_travel of indentation so that the stop force is continuous.">
      <Real start="5e4" min="0" max="1e7" unit="N.s/m"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="contact_load_limit" valueReference="1068" causality="parameter" variability="fixed" description="Normal contact force up to which the Hertz law holds: the TDB's static load rating, at which its most loaded contact reaches the elastic limit of bearing steel (4.2 GPa). Deflections beyond (contact_load_limit / contact_stiffness)^(1/contact_exponent) set bit 1 of model_validity.">
      <Real start="8700.0" min="1" max="1e9" unit="N"/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="temperature_limit" valueReference="1069" causality="parameter" variability="fixed" description="Highest race or rotor sleeve temperature for which the thermal model holds (tempering temperature of bearing steel); above it bit 4 of model_validity is set.">
      <Real start="473.15" min="1" max="2000" unit="K"/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="model_validity" valueReference="125" causality="output" variability="discrete" description="Where the plant's laws held since the previous communication point: 0 valid, else the sum of the reasons: 1 contact deflection beyond the Hertz range (contact_load_limit), 2 housing at its stop (support_travel), 4 race or sleeve above temperature_limit">
      <Integer/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="implicit_slip" valueReference="1070" causality="parameter" variability="fixed" description="true: an integrator step that the friction's relaxation of the slip would limit (a light race rolling under a large contact force) is an additive Runge–Kutta step, implicit in the slip's linearisation and explicit in the rest; false: every step explicit Dormand–Prince, the costlier reference. Same equations either way, every step within rel_tol and abs_tol.">
      <Boolean start="true"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="steps_in_communication_step" valueReference="130" causality="output" variability="discrete" description="Integrator steps (accepted plus rejected) the last communication step took: the work max_steps_per_communication_step bounds">
      <Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="98"/>
      <Unknown index="100"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="98"/>
      <Unknown index="100"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
