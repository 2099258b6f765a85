<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Glider"
  guid="{b68f4d4c-0b2e-4be3-b926-886668988ed4}"
  description="An inertia-propelled underwater glider in three dimensions (Kostka and Jarzebowska, JTAM 62(4), 2024, extended to the full rigid body after Leonard and Graver 2001): variable-mass momentum equations, hull plus ballast tank, pitch and roll battery, rudder, currents"
  generationTool="glider-fmu"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="Glider"
    completedIntegratorStepNotNeeded="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true">
    <SourceFiles>
      <File name="glider_physics.c"/>
      <File name="ode.c"/>
      <File name="glider_model.c"/>
      <File name="fmi2_layer.c"/>
      <File name="fmu_support.c"/>
      <File name="fmu_states.c"/>
    </SourceFiles>
  </ModelExchange>

  <CoSimulation
    modelIdentifier="Glider"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true">
    <SourceFiles>
      <File name="glider_physics.c"/>
      <File name="ode.c"/>
      <File name="glider_model.c"/>
      <File name="fmi2_layer.c"/>
      <File name="fmu_support.c"/>
      <File name="fmu_states.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="J"/>
    <Unit name="N"/>
    <Unit name="N.m"/>
    <Unit name="N.m.s/rad"/>
    <Unit name="kg"/>
    <Unit name="kg.m/s"/>
    <Unit name="kg.m2"/>
    <Unit name="kg.m2/s"/>
    <Unit name="kg.s/rad2"/>
    <Unit name="kg/(m.rad)"/>
    <Unit name="kg/(m.rad2)"/>
    <Unit name="kg/m"/>
    <Unit name="kg/m3"/>
    <Unit name="kg/rad"/>
    <Unit name="kg/s"/>
    <Unit name="m"/>
    <Unit name="m/s"/>
    <Unit name="m/s2"/>
    <Unit name="m3"/>
    <Unit name="rad"/>
    <Unit name="rad/s"/>
    <Unit name="s"/>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="calls that returned fmi2Error"/>
    <Category name="logAll" description="every call and what the integrator did"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="2000" stepSize="1"/>

  <ModelVariables>
    <!-- 1 --> <ScalarVariable name="m_h" valueReference="0" causality="parameter" variability="fixed" description="mass of the hull (Table 1)">
      <Real unit="kg" min="0.001" start="26.9"/>
    </ScalarVariable>
    <!-- 2 --> <ScalarVariable name="x_CB_h" valueReference="1" causality="parameter" variability="fixed" description="x of the hull centre of mass from the CB, forward positive (Table 1)">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 3 --> <ScalarVariable name="z_CB_h" valueReference="2" causality="parameter" variability="fixed" description="z of the hull centre of mass from the CB, down positive (Table 1)">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <!-- 4 --> <ScalarVariable name="I_CM_h" valueReference="3" causality="parameter" variability="fixed" description="pitch moment of inertia of the hull about its own centre of mass (Table 1)">
      <Real unit="kg.m2" min="0" start="5.919"/>
    </ScalarVariable>
    <!-- 5 --> <ScalarVariable name="z_CB_tank" valueReference="4" causality="parameter" variability="fixed" description="z of the tank water's centre of mass from the CB, down positive (Table 1)">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --> <ScalarVariable name="x_CB_tank_empty" valueReference="5" causality="parameter" variability="fixed" description="x of the tank water's centre of mass as the fill goes to zero: the tank's aft (inlet) end">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --> <ScalarVariable name="x_CB_tank_full" valueReference="6" causality="parameter" variability="fixed" description="x of the tank water's centre of mass when the tank is full; linear in the fill in between (prismatic tank filled along the hull axis)">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <!-- 8 --> <ScalarVariable name="tank_capacity" valueReference="7" causality="parameter" variability="fixed" description="mass of water the full tank holds">
      <Real unit="kg" min="0" start="2.5"/>
    </ScalarVariable>
    <!-- 9 --> <ScalarVariable name="pump_rate" valueReference="8" causality="parameter" variability="fixed" description="largest mass flow the pump moves, in or out">
      <Real unit="kg/s" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- 10 --> <ScalarVariable name="pump_time_constant" valueReference="9" causality="parameter" variability="fixed" description="time constant with which the tank approaches a nearby command (below the rate limit)">
      <Real unit="s" min="0" start="2.0"/>
    </ScalarVariable>
    <!-- 11 --> <ScalarVariable name="g" valueReference="10" causality="parameter" variability="fixed" description="acceleration due to gravity (Table 1)">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- 12 --> <ScalarVariable name="v" valueReference="11" causality="parameter" variability="fixed" description="displaced volume of the glider (Table 1)">
      <Real unit="m3" min="0" start="0.0274"/>
    </ScalarVariable>
    <!-- 13 --> <ScalarVariable name="rho" valueReference="12" causality="parameter" variability="fixed" description="density of sea water (Table 1)">
      <Real unit="kg/m3" min="0" start="1023.6"/>
    </ScalarVariable>
    <!-- 14 --> <ScalarVariable name="K_D0" valueReference="13" causality="parameter" variability="fixed" description="drag coefficient at zero angle of attack (Table 1)">
      <Real unit="kg/m" min="0" start="7.19"/>
    </ScalarVariable>
    <!-- 15 --> <ScalarVariable name="K_D" valueReference="14" causality="parameter" variability="fixed" description="drag coefficient of the square of the angle of attack (Table 1)">
      <Real unit="kg/(m.rad2)" min="0" start="386.29"/>
    </ScalarVariable>
    <!-- 16 --> <ScalarVariable name="K_alpha" valueReference="15" causality="parameter" variability="fixed" description="lift coefficient of the angle of attack (Table 1)">
      <Real unit="kg/(m.rad)" start="440.99"/>
    </ScalarVariable>
    <!-- 17 --> <ScalarVariable name="K_M" valueReference="16" causality="parameter" variability="fixed" description="pitch moment coefficient of the angle of attack (Table 1)">
      <Real unit="kg/rad" start="65.84"/>
    </ScalarVariable>
    <!-- 18 --> <ScalarVariable name="K_Q" valueReference="17" causality="parameter" variability="fixed" description="pitch damping coefficient of the pitch rate (Table 1)">
      <Real unit="kg.s/rad2" min="0" start="205.64"/>
    </ScalarVariable>
    <!-- 19 --> <ScalarVariable name="added_mass_U" valueReference="18" causality="parameter" variability="fixed" description="added mass of the surrounding water in surge (not in the paper's model: 0 reproduces it)">
      <Real unit="kg" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 20 --> <ScalarVariable name="added_mass_W" valueReference="19" causality="parameter" variability="fixed" description="added mass of the surrounding water in heave (not in the paper's model: 0 reproduces it)">
      <Real unit="kg" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 21 --> <ScalarVariable name="added_inertia_Q" valueReference="20" causality="parameter" variability="fixed" description="added pitch inertia of the surrounding water (not in the paper's model: 0 reproduces it)">
      <Real unit="kg.m2" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 22 --> <ScalarVariable name="x0" valueReference="21" causality="parameter" variability="fixed" description="initial x of the CB">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 23 --> <ScalarVariable name="z0" valueReference="22" causality="parameter" variability="fixed" description="initial z (depth) of the CB">
      <Real unit="m" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 24 --> <ScalarVariable name="theta0" valueReference="23" causality="parameter" variability="fixed" description="initial pitch, nose up positive (Section 4: pi/8)">
      <Real unit="rad" start="0.39269908169872414"/>
    </ScalarVariable>
    <!-- 25 --> <ScalarVariable name="U0" valueReference="24" causality="parameter" variability="fixed" description="initial surge velocity along e1 (Section 4)">
      <Real unit="m/s" start="0.5"/>
    </ScalarVariable>
    <!-- 26 --> <ScalarVariable name="W0" valueReference="25" causality="parameter" variability="fixed" description="initial heave velocity along e3 (Section 4)">
      <Real unit="m/s" start="0.25"/>
    </ScalarVariable>
    <!-- 27 --> <ScalarVariable name="Q0" valueReference="26" causality="parameter" variability="fixed" description="initial pitch rate">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 28 --> <ScalarVariable name="tolerance" valueReference="27" causality="parameter" variability="fixed" description="relative (and absolute, in SI units) error tolerance of the internal integrator (Dormand-Prince 5(4), switching to Rosenbrock-W ROS34PW2 where the flight is stiff); 1e-6 keeps the position within 1e-6 m over an hour">
      <Real unit="1" min="1e-13" max="0.1" start="1e-06"/>
    </ScalarVariable>
    <!-- 29 --> <ScalarVariable name="ballast_mass" valueReference="28" causality="input" variability="continuous" description="commanded water mass in the tank; the tank follows it at the pump rate; values outside [0, tank_capacity] are clamped with a warning">
      <Real unit="kg" min="0" start="2.2"/>
    </ScalarVariable>
    <!-- 30 --> <ScalarVariable name="x" valueReference="29" causality="output" variability="continuous" initial="calculated" description="position of the CB along the start frame's x axis (horizontal, along heading0), over ground">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 31 --> <ScalarVariable name="z" valueReference="30" causality="output" variability="continuous" initial="calculated" description="depth of the CB (z positive down)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 32 --> <ScalarVariable name="theta" valueReference="31" causality="output" variability="continuous" initial="calculated" description="pitch angle, nose up positive">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 33 --> <ScalarVariable name="U" valueReference="32" causality="output" variability="continuous" initial="calculated" description="surge velocity of the CB along e1">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 34 --> <ScalarVariable name="W" valueReference="33" causality="output" variability="continuous" initial="calculated" description="heave velocity of the CB along e3">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 35 --> <ScalarVariable name="Q" valueReference="34" causality="output" variability="continuous" initial="calculated" description="pitch rate about e2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 36 --> <ScalarVariable name="speed" valueReference="35" causality="output" variability="continuous" initial="calculated" description="speed of the CB through the water, sqrt(U^2 + V^2 + W^2) (V0 = sqrt(U^2 + W^2) in the vertical plane)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 37 --> <ScalarVariable name="alpha" valueReference="36" causality="output" variability="continuous" initial="calculated" description="angle of attack atan2(W, U)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 38 --> <ScalarVariable name="glide_path_angle" valueReference="37" causality="output" variability="continuous" initial="calculated" description="angle of the CB's velocity through the water above the horizontal (theta - alpha in the vertical plane)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 39 --> <ScalarVariable name="tank_mass" valueReference="38" causality="output" variability="continuous" initial="calculated" description="mass of water actually in the tank">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- 40 --> <ScalarVariable name="tank_mass_rate" valueReference="39" causality="output" variability="continuous" initial="calculated" description="pump flow into the tank">
      <Real unit="kg/s" derivative="39"/>
    </ScalarVariable>
    <!-- 41 --> <ScalarVariable name="x_CB_tank" valueReference="40" causality="output" variability="continuous" initial="calculated" description="x of the tank water's centre of mass from the CB">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 42 --> <ScalarVariable name="x_CB_CM" valueReference="41" causality="output" variability="continuous" initial="calculated" description="x of the glider's centre of mass from the CB">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 43 --> <ScalarVariable name="z_CB_CM" valueReference="42" causality="output" variability="continuous" initial="calculated" description="z of the glider's centre of mass from the CB">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 44 --> <ScalarVariable name="net_buoyancy" valueReference="43" causality="output" variability="continuous" initial="calculated" description="buoyancy minus weight, (rho v - M) g: positive rises">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 45 --> <ScalarVariable name="momentum_x" valueReference="44" causality="output" variability="continuous" initial="calculated" description="x component of the linear momentum (start frame, relative to the water)">
      <Real unit="kg.m/s"/>
    </ScalarVariable>
    <!-- 46 --> <ScalarVariable name="momentum_z" valueReference="45" causality="output" variability="continuous" initial="calculated" description="z component of the linear momentum (start frame, relative to the water)">
      <Real unit="kg.m/s"/>
    </ScalarVariable>
    <!-- 47 --> <ScalarVariable name="angular_momentum" valueReference="46" causality="output" variability="continuous" initial="calculated" description="y component of the angular momentum about the start frame's origin (the vertical plane's angular momentum)">
      <Real unit="kg.m2/s"/>
    </ScalarVariable>
    <!-- 48 --> <ScalarVariable name="mechanical_energy" valueReference="47" causality="output" variability="continuous" initial="calculated" description="kinetic energy (relative to the water) plus the potential of weight and buoyancy (zero at the surface)">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 49 --> <ScalarVariable name="x_rate" valueReference="48" causality="output" variability="continuous" initial="calculated" description="velocity of the CB over ground along the start frame's x axis, dx/dt">
      <Real unit="m/s" derivative="30"/>
    </ScalarVariable>
    <!-- 50 --> <ScalarVariable name="z_rate" valueReference="49" causality="output" variability="continuous" initial="calculated" description="vertical velocity of the CB over ground, dz/dt (positive down)">
      <Real unit="m/s" derivative="31"/>
    </ScalarVariable>
    <!-- 51 --> <ScalarVariable name="momentum_U" valueReference="50" causality="local" variability="continuous" initial="calculated" description="body-frame momentum along e1, dT/dU (a continuous state)">
      <Real unit="kg.m/s"/>
    </ScalarVariable>
    <!-- 52 --> <ScalarVariable name="momentum_W" valueReference="51" causality="local" variability="continuous" initial="calculated" description="body-frame momentum along e3, dT/dW (a continuous state)">
      <Real unit="kg.m/s"/>
    </ScalarVariable>
    <!-- 53 --> <ScalarVariable name="angular_momentum_CB" valueReference="52" causality="local" variability="continuous" initial="calculated" description="angular momentum about the CB along e2, dT/dQ (a continuous state)">
      <Real unit="kg.m2/s"/>
    </ScalarVariable>
    <!-- 54 --> <ScalarVariable name="der_momentum_U" valueReference="53" causality="local" variability="continuous" initial="calculated" description="time derivative of momentum_U">
      <Real unit="N" derivative="51"/>
    </ScalarVariable>
    <!-- 55 --> <ScalarVariable name="der_momentum_W" valueReference="54" causality="local" variability="continuous" initial="calculated" description="time derivative of momentum_W">
      <Real unit="N" derivative="52"/>
    </ScalarVariable>
    <!-- 56 --> <ScalarVariable name="der_angular_momentum_CB" valueReference="55" causality="local" variability="continuous" initial="calculated" description="time derivative of angular_momentum_CB">
      <Real unit="N.m" derivative="53"/>
    </ScalarVariable>
    <!-- 57 --> <ScalarVariable name="max_integrator_steps" valueReference="56" causality="parameter" variability="fixed" description="most integrator steps one fmi2DoStep may take; a step that needs more ends with fmi2Discard, so that no call can hang">
      <Real unit="1" min="1" max="1e9" start="2000000.0"/>
    </ScalarVariable>
    <!-- 58 --> <ScalarVariable name="integrator_steps" valueReference="57" causality="output" variability="discrete" initial="calculated" description="accepted steps of the internal integrator since initialization (co-simulation)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 59 --> <ScalarVariable name="rhs_evaluations" valueReference="58" causality="output" variability="discrete" initial="calculated" description="evaluations of the right-hand side by the internal integrator since initialization (co-simulation)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 60 --> <ScalarVariable name="stiff_steps" valueReference="59" causality="output" variability="discrete" initial="calculated" description="of the integrator_steps, those taken by the Rosenbrock-W method on stiff stretches (co-simulation)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 61 --> <ScalarVariable name="battery_position" valueReference="60" causality="input" variability="continuous" description="commanded offset of the pitch battery along e1 from battery_x, forward positive; the battery follows it at battery_speed; at most half a metre either way (more than any glider's battery travels: a Slocum's about 2.5 cm)">
      <Real unit="m" min="-0.5" max="0.5" start="0.0"/>
    </ScalarVariable>
    <!-- 62 --> <ScalarVariable name="battery_mass" valueReference="61" causality="parameter" variability="fixed" description="mass of the pitch battery, part of m_h and of the hull's centre of mass and inertia at offset 0 (not in the paper: 0 reproduces it)">
      <Real unit="kg" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 63 --> <ScalarVariable name="battery_x" valueReference="62" causality="parameter" variability="fixed" description="x of the battery's centre of mass from the CB at offset 0, forward positive">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 64 --> <ScalarVariable name="battery_z" valueReference="63" causality="parameter" variability="fixed" description="z of the battery's centre of mass from the CB, down positive">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 65 --> <ScalarVariable name="battery_speed" valueReference="64" causality="parameter" variability="fixed" description="largest speed at which the battery moves along e1">
      <Real unit="m/s" min="0" start="0.005"/>
    </ScalarVariable>
    <!-- 66 --> <ScalarVariable name="battery_time_constant" valueReference="65" causality="parameter" variability="fixed" description="time constant with which the battery approaches a nearby command (below the speed limit)">
      <Real unit="s" min="0" start="1.0"/>
    </ScalarVariable>
    <!-- 67 --> <ScalarVariable name="surface_z" valueReference="66" causality="parameter" variability="fixed" description="depth z of the sea surface (negative: above the origin); the default -1e9 m puts it out of reach, which is the paper's model with a constant displaced volume">
      <Real unit="m" start="-1000000000.0"/>
    </ScalarVariable>
    <!-- 68 --> <ScalarVariable name="hull_height" valueReference="67" causality="parameter" variability="fixed" description="vertical extent of the hull about the CB over which the displaced volume shrinks to zero at the surface (smooth law, see docs/model.md)">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- 69 --> <ScalarVariable name="battery_offset" valueReference="68" causality="output" variability="continuous" initial="calculated" description="actual offset of the battery along e1 from battery_x (a continuous state)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 70 --> <ScalarVariable name="battery_rate" valueReference="69" causality="output" variability="continuous" initial="calculated" description="battery velocity along e1 relative to the hull">
      <Real unit="m/s" derivative="69"/>
    </ScalarVariable>
    <!-- 71 --> <ScalarVariable name="displaced_volume" valueReference="70" causality="output" variability="continuous" initial="calculated" description="volume of the hull under water: v away from the surface">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- 72 --> <ScalarVariable name="density_offset" valueReference="71" causality="input" variability="continuous" description="in-situ density of the water around the glider minus rho (a stratified sea, a compressible hull as an equivalent density); 0 is the paper's uniform water; at most 250 kg/m3 either way (fresh water is 1000, the Dead Sea 1240 kg/m3: for other fluids set rho)">
      <Real unit="kg/m3" min="-250" max="250" start="0.0"/>
    </ScalarVariable>
    <!-- 73 --> <ScalarVariable name="rudder_angle" valueReference="72" causality="input" variability="continuous" description="commanded rudder angle (Slocum's fin, m_fin), positive turns the glider to starboard (its heading increases); values outside +-rudder_limit are clamped with a warning">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 74 --> <ScalarVariable name="battery_roll" valueReference="73" causality="input" variability="continuous" description="commanded turn of the battery about e1 (Seaglider's roll control), positive moves its mass to starboard so that the glider rolls starboard down; values outside +-battery_roll_limit are clamped with a warning">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 75 --> <ScalarVariable name="current_north" valueReference="74" causality="input" variability="continuous" description="northward velocity of the water (uniform); the glider flies through the water and its position moves over ground">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 76 --> <ScalarVariable name="current_east" valueReference="75" causality="input" variability="continuous" description="eastward velocity of the water (uniform)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 77 --> <ScalarVariable name="current_down" valueReference="76" causality="input" variability="continuous" description="downward velocity of the water (uniform)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 78 --> <ScalarVariable name="I_CM_h_roll" valueReference="77" causality="parameter" variability="fixed" description="roll moment of inertia of the hull about e1 through its own centre of mass (not in Table 1: a uniform cylinder of the hull's mass, volume and pitch inertia, see docs/three-dimensions.md)">
      <Real unit="kg.m2" min="0" start="0.0724"/>
    </ScalarVariable>
    <!-- 79 --> <ScalarVariable name="I_CM_h_yaw" valueReference="78" causality="parameter" variability="fixed" description="yaw moment of inertia of the hull about e3 through its own centre of mass (not in Table 1: that cylinder's, equal to its pitch inertia I_CM_h)">
      <Real unit="kg.m2" min="0" start="5.919"/>
    </ScalarVariable>
    <!-- 80 --> <ScalarVariable name="K_beta" valueReference="79" causality="parameter" variability="fixed" description="side force coefficient of the side-slip angle: side force K_beta beta V^2 against the side-slip (Zhang et al., Ocean Eng. 60, 2013: the Seawing glider's, whose longitudinal coefficients are Table 1's)">
      <Real unit="kg/(m.rad)" start="115.65"/>
    </ScalarVariable>
    <!-- 81 --> <ScalarVariable name="K_MR" valueReference="80" causality="parameter" variability="fixed" description="roll moment coefficient of the side-slip angle: roll moment -K_MR beta V^2, positive rolls away from the side-slip (Zhang et al. 2013)">
      <Real unit="kg/rad" start="58.27"/>
    </ScalarVariable>
    <!-- 82 --> <ScalarVariable name="K_P" valueReference="81" causality="parameter" variability="fixed" description="roll damping coefficient of the roll rate: roll moment -K_P P V^2 (Zhang et al. 2013)">
      <Real unit="kg.s/rad2" min="0" start="19.83"/>
    </ScalarVariable>
    <!-- 83 --> <ScalarVariable name="K_MY" valueReference="82" causality="parameter" variability="fixed" description="yaw moment coefficient of the side-slip angle: yaw moment K_MY beta V^2, positive turns the nose into the flow (Zhang et al. 2013)">
      <Real unit="kg/rad" start="34.1"/>
    </ScalarVariable>
    <!-- 84 --> <ScalarVariable name="K_R" valueReference="83" causality="parameter" variability="fixed" description="yaw damping coefficient of the yaw rate: yaw moment -K_R R V^2 (Zhang et al. 2013)">
      <Real unit="kg.s/rad2" min="0" start="389.3"/>
    </ScalarVariable>
    <!-- 85 --> <ScalarVariable name="K_delta" valueReference="84" causality="parameter" variability="fixed" description="side force coefficient of the rudder: its lift K_delta rudder_angle V^2 along -e2 of the flow frame (across the flow, so that it does no work; along -e2 without side-slip), a stern rudder pushing the tail to port (K_MY_delta over a 0.75 m arm, docs/three-dimensions.md)">
      <Real unit="kg/(m.rad)" start="31.5"/>
    </ScalarVariable>
    <!-- 86 --> <ScalarVariable name="K_MY_delta" valueReference="85" causality="parameter" variability="fixed" description="yaw moment coefficient of the rudder: yaw moment K_MY_delta rudder_angle V^2 (estimated from the sample Slocum recording's heading rate, docs/three-dimensions.md)">
      <Real unit="kg/rad" start="23.6"/>
    </ScalarVariable>
    <!-- 87 --> <ScalarVariable name="K_MR_delta" valueReference="86" causality="parameter" variability="fixed" description="roll moment coefficient of the rudder: roll moment K_MR_delta rudder_angle V^2 (no source gives one: 0)">
      <Real unit="kg/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 88 --> <ScalarVariable name="added_mass_V" valueReference="87" causality="parameter" variability="fixed" description="added mass of the surrounding water in sway (not in the paper, whose flight stays in its plane: slender-body theory for the hull, the displaced mass rho v; see docs/three-dimensions.md)">
      <Real unit="kg" min="0" start="28.05"/>
    </ScalarVariable>
    <!-- 89 --> <ScalarVariable name="added_inertia_P" valueReference="88" causality="parameter" variability="fixed" description="added roll inertia of the surrounding water (not in the paper: strip theory for a Slocum-size wing pair, the hull of revolution adds none; see docs/three-dimensions.md)">
      <Real unit="kg.m2" min="0" start="0.907"/>
    </ScalarVariable>
    <!-- 90 --> <ScalarVariable name="added_inertia_R" valueReference="89" causality="parameter" variability="fixed" description="added yaw inertia of the surrounding water (not in the paper: slender-body theory for the hull, rho v L^2 / 12; see docs/three-dimensions.md)">
      <Real unit="kg.m2" min="0" start="6.13"/>
    </ScalarVariable>
    <!-- 91 --> <ScalarVariable name="rudder_limit" valueReference="90" causality="parameter" variability="fixed" description="largest rudder angle either way; a command beyond it is clamped (Slocum's f_fin_safety_max, 0.45 rad)">
      <Real unit="rad" min="0" start="0.45"/>
    </ScalarVariable>
    <!-- 92 --> <ScalarVariable name="battery_roll_limit" valueReference="91" causality="parameter" variability="fixed" description="largest battery roll either way; a command beyond it is clamped (Slocum's f_battroll_safety_max, 0.52 rad)">
      <Real unit="rad" min="0" max="3.141592653589793" start="0.52"/>
    </ScalarVariable>
    <!-- 93 --> <ScalarVariable name="battery_roll_speed" valueReference="92" causality="parameter" variability="fixed" description="largest rate at which the battery turns about e1 (Slocum's f_battroll_nominal_vel, 0.09 rad/s)">
      <Real unit="rad/s" min="0" start="0.09"/>
    </ScalarVariable>
    <!-- 94 --> <ScalarVariable name="battery_roll_time_constant" valueReference="93" causality="parameter" variability="fixed" description="time constant with which the battery's roll approaches a nearby command (below the rate limit)">
      <Real unit="s" min="0" start="1.0"/>
    </ScalarVariable>
    <!-- 95 --> <ScalarVariable name="y0" valueReference="94" causality="parameter" variability="fixed" description="initial y of the CB (to starboard of heading0)">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 96 --> <ScalarVariable name="roll0" valueReference="95" causality="parameter" variability="fixed" description="initial roll, starboard down positive">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 97 --> <ScalarVariable name="heading0" valueReference="96" causality="parameter" variability="fixed" description="compass heading of the start frame's x axis, clockwise from north: the glider starts on this heading (yaw 0)">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 98 --> <ScalarVariable name="V0" valueReference="97" causality="parameter" variability="fixed" description="initial sway velocity along e2 (to starboard)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 99 --> <ScalarVariable name="P0" valueReference="98" causality="parameter" variability="fixed" description="initial roll rate">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 100 --> <ScalarVariable name="R0" valueReference="99" causality="parameter" variability="fixed" description="initial yaw rate">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 101 --> <ScalarVariable name="y" valueReference="100" causality="output" variability="continuous" initial="calculated" description="position of the CB to starboard of the start frame's x axis (over ground)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 102 --> <ScalarVariable name="roll" valueReference="101" causality="output" variability="continuous" initial="calculated" description="roll angle phi, starboard down positive (a continuous state)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 103 --> <ScalarVariable name="yaw" valueReference="102" causality="output" variability="continuous" initial="calculated" description="yaw angle psi from the start frame's x axis, clockwise seen from above: the heading change since the start, not wrapped (a continuous state)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 104 --> <ScalarVariable name="heading" valueReference="103" causality="output" variability="continuous" initial="calculated" description="compass heading of the glider's e1 axis, heading0 + yaw wrapped into [0, 2 pi)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 105 --> <ScalarVariable name="north" valueReference="104" causality="output" variability="continuous" initial="calculated" description="northward position of the CB over ground from the start frame's origin">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 106 --> <ScalarVariable name="east" valueReference="105" causality="output" variability="continuous" initial="calculated" description="eastward position of the CB over ground from the start frame's origin">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 107 --> <ScalarVariable name="V" valueReference="106" causality="output" variability="continuous" initial="calculated" description="sway velocity of the CB through the water along e2">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 108 --> <ScalarVariable name="P" valueReference="107" causality="output" variability="continuous" initial="calculated" description="roll rate about e1">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 109 --> <ScalarVariable name="R" valueReference="108" causality="output" variability="continuous" initial="calculated" description="yaw rate about e3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 110 --> <ScalarVariable name="side_slip" valueReference="109" causality="output" variability="continuous" initial="calculated" description="side-slip angle asin(V / speed), positive with the flow from starboard">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 111 --> <ScalarVariable name="y_rate" valueReference="110" causality="output" variability="continuous" initial="calculated" description="velocity of the CB over ground to starboard of the start frame, dy/dt">
      <Real unit="m/s" derivative="101"/>
    </ScalarVariable>
    <!-- 112 --> <ScalarVariable name="north_rate" valueReference="111" causality="output" variability="continuous" initial="calculated" description="northward velocity of the CB over ground">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 113 --> <ScalarVariable name="east_rate" valueReference="112" causality="output" variability="continuous" initial="calculated" description="eastward velocity of the CB over ground">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 114 --> <ScalarVariable name="roll_rate" valueReference="113" causality="output" variability="continuous" initial="calculated" description="rate of the roll angle, d(roll)/dt">
      <Real unit="rad/s" derivative="102"/>
    </ScalarVariable>
    <!-- 115 --> <ScalarVariable name="turn_rate" valueReference="114" causality="output" variability="continuous" initial="calculated" description="rate of the heading, d(yaw)/dt: positive turns to starboard">
      <Real unit="rad/s" derivative="103"/>
    </ScalarVariable>
    <!-- 116 --> <ScalarVariable name="momentum_y" valueReference="115" causality="output" variability="continuous" initial="calculated" description="y component of the linear momentum (start frame, relative to the water)">
      <Real unit="kg.m/s"/>
    </ScalarVariable>
    <!-- 117 --> <ScalarVariable name="angular_momentum_x" valueReference="116" causality="output" variability="continuous" initial="calculated" description="x component of the angular momentum about the start frame's origin">
      <Real unit="kg.m2/s"/>
    </ScalarVariable>
    <!-- 118 --> <ScalarVariable name="angular_momentum_z" valueReference="117" causality="output" variability="continuous" initial="calculated" description="z component of the angular momentum about the start frame's origin">
      <Real unit="kg.m2/s"/>
    </ScalarVariable>
    <!-- 119 --> <ScalarVariable name="y_CB_CM" valueReference="118" causality="output" variability="continuous" initial="calculated" description="y of the glider's centre of mass from the CB (a rolled battery moves it)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 120 --> <ScalarVariable name="battery_roll_angle" valueReference="119" causality="output" variability="continuous" initial="calculated" description="actual turn of the battery about e1, its mass to starboard positive (a continuous state)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 121 --> <ScalarVariable name="battery_roll_angle_rate" valueReference="120" causality="output" variability="continuous" initial="calculated" description="rate at which the battery turns about e1">
      <Real unit="rad/s" derivative="120"/>
    </ScalarVariable>
    <!-- 122 --> <ScalarVariable name="momentum_V" valueReference="121" causality="local" variability="continuous" initial="calculated" description="body-frame momentum along e2, dT/dV (a continuous state)">
      <Real unit="kg.m/s"/>
    </ScalarVariable>
    <!-- 123 --> <ScalarVariable name="angular_momentum_CB_x" valueReference="122" causality="local" variability="continuous" initial="calculated" description="angular momentum about the CB along e1, dT/dP (a continuous state)">
      <Real unit="kg.m2/s"/>
    </ScalarVariable>
    <!-- 124 --> <ScalarVariable name="angular_momentum_CB_z" valueReference="123" causality="local" variability="continuous" initial="calculated" description="angular momentum about the CB along e3, dT/dR (a continuous state)">
      <Real unit="kg.m2/s"/>
    </ScalarVariable>
    <!-- 125 --> <ScalarVariable name="der_momentum_V" valueReference="124" causality="local" variability="continuous" initial="calculated" description="time derivative of momentum_V">
      <Real unit="N" derivative="122"/>
    </ScalarVariable>
    <!-- 126 --> <ScalarVariable name="der_angular_momentum_CB_x" valueReference="125" causality="local" variability="continuous" initial="calculated" description="time derivative of angular_momentum_CB_x">
      <Real unit="N.m" derivative="123"/>
    </ScalarVariable>
    <!-- 127 --> <ScalarVariable name="der_angular_momentum_CB_z" valueReference="126" causality="local" variability="continuous" initial="calculated" description="time derivative of angular_momentum_CB_z">
      <Real unit="N.m" derivative="124"/>
    </ScalarVariable>
    <!-- 128 --> <ScalarVariable name="pitch_rate" valueReference="127" causality="output" variability="continuous" initial="calculated" description="rate of the pitch angle, d(theta)/dt (Q in the vertical plane)">
      <Real unit="rad/s" derivative="32"/>
    </ScalarVariable>
    <!-- 129 --> <ScalarVariable name="water_north" valueReference="128" causality="output" variability="continuous" initial="calculated" description="northward position of the CB through the water: north less the water's own northward displacement since the start (the integral of current_north as set, value and rate), as an ideal speed log and compass would dead-reckon it">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 130 --> <ScalarVariable name="water_east" valueReference="129" causality="output" variability="continuous" initial="calculated" description="eastward position of the CB through the water: east less the integral of current_east as set">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 131 --> <ScalarVariable name="K_P_linear" valueReference="130" causality="parameter" variability="fixed" description="roll damping linear in the roll rate, independent of the speed: roll moment -K_P_linear P (not in the paper: 0; the viscous and wave damping that remains at low speed, where the quadratic law vanishes)">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- 132 --> <ScalarVariable name="K_Q_linear" valueReference="131" causality="parameter" variability="fixed" description="pitch damping linear in the body rate Q, independent of the speed: pitch moment -K_Q_linear Q (not in the paper: 0; a glider at rest on the surface is damped by it)">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- 133 --> <ScalarVariable name="K_R_linear" valueReference="132" causality="parameter" variability="fixed" description="yaw damping linear in the yaw rate, independent of the speed: yaw moment -K_R_linear R (not in the paper: 0)">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- 134 --> <ScalarVariable name="hull_length" valueReference="133" causality="parameter" variability="fixed" description="length of the hull along e1, centred on the CB, over which its buoyancy is spread at the surface: each section immersed by the smooth law at its own depth, so that a pitched hull in the waterline is righted by its emerged end (0: the buoyancy acts at the CB, the point law; under water the two are the same)">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <!-- 135 --> <ScalarVariable name="K_MR_alpha" valueReference="134" causality="parameter" variability="fixed" description="roll moment coefficient of the angle of attack: roll moment K_MR_alpha alpha V^2, positive rolling starboard down at a positive angle of attack (a glider's asymmetry: a twisted wing, a wing set at a small incidence; not in the paper: 0, a symmetric glider; with it nonzero no flight stays in the vertical plane; docs/three-dimensions.md)">
      <Real unit="kg/rad" start="0"/>
    </ScalarVariable>
    <!-- 136 --> <ScalarVariable name="K_MY_alpha" valueReference="135" causality="parameter" variability="fixed" description="yaw moment coefficient of the angle of attack: yaw moment K_MY_alpha alpha V^2, positive turning to starboard at a positive angle of attack (a glider's asymmetry: a bent fin, a fin set at a small incidence to the lift's flow; not in the paper: 0; docs/three-dimensions.md)">
      <Real unit="kg/rad" start="0"/>
    </ScalarVariable>
    <!-- 137 --> <ScalarVariable name="current_pressure_gradient" valueReference="136" causality="parameter" variability="fixed" description="the share of the current's rate that is the water's own acceleration, whose pressure gradient pushes the displaced volume too: 1, a uniform current that changes in time (the force of the current's rate is -(M - rho v f) a_c); 0, a steady current that varies in space, which the glider crosses (a_c is then its rate along the glider's path, an ocean model's current at the glider's depth, and no pressure gradient goes with it: -M a_c); between, a mixture (docs/three-dimensions.md)">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="30" dependencies="30" dependenciesKind="constant"/>
      <Unknown index="31" dependencies="31" dependenciesKind="constant"/>
      <Unknown index="32" dependencies="32" dependenciesKind="constant"/>
      <Unknown index="33" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="29 32 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="39" dependenciesKind="constant"/>
      <Unknown index="40" dependencies="29 39" dependenciesKind="dependent dependent"/>
      <Unknown index="41" dependencies="39" dependenciesKind="fixed"/>
      <Unknown index="42" dependencies="39 69" dependenciesKind="dependent dependent"/>
      <Unknown index="43" dependencies="39 120" dependenciesKind="dependent dependent"/>
      <Unknown index="44" dependencies="31 39 72" dependenciesKind="dependent fixed dependent"/>
      <Unknown index="45" dependencies="32 51 52 102 103 122" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="32 51 52 102 122" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="30 31 32 51 52 53 102 103 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="48" dependencies="29 31 32 39 51 52 53 61 69 72 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="49" dependencies="29 32 39 51 52 53 61 69 74 75 76 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="50" dependencies="29 32 39 51 52 53 61 69 74 77 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="" dependenciesKind=""/>
      <Unknown index="60" dependencies="" dependenciesKind=""/>
      <Unknown index="69" dependencies="69" dependenciesKind="constant"/>
      <Unknown index="70" dependencies="61 69" dependenciesKind="dependent dependent"/>
      <Unknown index="71" dependencies="31" dependenciesKind="dependent"/>
      <Unknown index="101" dependencies="101" dependenciesKind="constant"/>
      <Unknown index="102" dependencies="102" dependenciesKind="constant"/>
      <Unknown index="103" dependencies="103" dependenciesKind="constant"/>
      <Unknown index="104" dependencies="103" dependenciesKind="dependent"/>
      <Unknown index="105" dependencies="30 101" dependenciesKind="fixed fixed"/>
      <Unknown index="106" dependencies="30 101" dependenciesKind="fixed fixed"/>
      <Unknown index="107" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="108" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="109" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="110" dependencies="29 39 51 52 53 61 69 74 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="29 32 39 51 52 53 61 69 74 75 76 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="112" dependencies="29 32 39 51 52 53 61 69 74 75 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="113" dependencies="29 32 39 51 52 53 61 69 74 76 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="114" dependencies="29 32 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="115" dependencies="29 32 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="116" dependencies="32 51 52 102 103 122" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="117" dependencies="31 32 51 52 53 101 102 103 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="118" dependencies="30 32 51 52 53 101 102 103 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="119" dependencies="39 120" dependenciesKind="dependent dependent"/>
      <Unknown index="120" dependencies="120" dependenciesKind="constant"/>
      <Unknown index="121" dependencies="74 120" dependenciesKind="dependent dependent"/>
      <Unknown index="128" dependencies="29 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="129" dependencies="30 101" dependenciesKind="fixed fixed"/>
      <Unknown index="130" dependencies="30 101" dependenciesKind="fixed fixed"/>
    </Outputs>
    <Derivatives>
      <Unknown index="49" dependencies="29 32 39 51 52 53 61 69 74 75 76 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="50" dependencies="29 32 39 51 52 53 61 69 74 77 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="128" dependencies="29 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="29 31 32 39 51 52 53 61 69 72 73 74 75 76 77 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="29 31 32 39 51 52 53 61 69 72 73 74 75 76 77 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="29 32 39 51 52 53 61 69 74 75 76 77 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="29 39" dependenciesKind="dependent dependent"/>
      <Unknown index="70" dependencies="61 69" dependenciesKind="dependent dependent"/>
      <Unknown index="111" dependencies="29 32 39 51 52 53 61 69 74 75 76 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="114" dependencies="29 32 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="115" dependencies="29 32 39 51 52 53 61 69 74 102 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="125" dependencies="29 31 32 39 51 52 53 61 69 72 73 74 75 76 77 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="126" dependencies="29 32 39 51 52 53 61 69 73 74 75 76 77 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="127" dependencies="29 32 39 51 52 53 61 69 73 74 75 76 77 102 103 120 122 123 124" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="121" dependencies="74 120" dependenciesKind="dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="30" dependencies="22"/>
      <Unknown index="31" dependencies="23"/>
      <Unknown index="32" dependencies="24"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="69" dependencies="61"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="101" dependencies="95"/>
      <Unknown index="102" dependencies="96"/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies="97"/>
      <Unknown index="105" dependencies="22 95 97"/>
      <Unknown index="106" dependencies="22 95 97"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120" dependencies="74 92"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129" dependencies="22 95 97"/>
      <Unknown index="130" dependencies="22 95 97"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
