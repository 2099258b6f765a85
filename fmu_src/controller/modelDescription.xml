<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BallastController"
  guid="{a0b49302-0cd8-4029-9310-e8d9211a6ae0}"
  description="Mission controller of an underwater glider (the BallastController grown): the yo between depth limits on the ballast, a heading autopilot on the rudder, waypoints with a current-corrected heading, surfacing for a GPS fix that estimates the current, dead reckoning through the water"
  generationTool="glider-fmu"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="BallastController"
    canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="true">
    <SourceFiles>
      <File name="controller_model.c"/>
      <File name="fmi2_layer.c"/>
      <File name="fmu_support.c"/>
      <File name="fmu_states.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="kg"/>
    <Unit name="m"/>
    <Unit name="s"/>
    <Unit name="1/s"/>
    <Unit name="rad"/>
    <Unit name="rad/s"/>
    <Unit name="m/s"/>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="calls that returned fmi2Error"/>
    <Category name="logAll" description="every inflection, waypoint and fix"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="3000" stepSize="1"/>

  <ModelVariables>
    <!-- 1 --> <ScalarVariable name="target_depth" valueReference="0" causality="parameter" variability="fixed" description="depth at which a dive inflects to a climb (z positive down)">
      <Real unit="m" start="30.0"/>
    </ScalarVariable>
    <!-- 2 --> <ScalarVariable name="surface_depth" valueReference="1" causality="parameter" variability="fixed" description="depth at which a climb inflects to a dive; must be shallower than target_depth">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <!-- 3 --> <ScalarVariable name="heavy_mass" valueReference="2" causality="parameter" variability="fixed" description="water mass commanded for a dive">
      <Real unit="kg" min="0" start="2.2"/>
    </ScalarVariable>
    <!-- 4 --> <ScalarVariable name="light_mass" valueReference="3" causality="parameter" variability="fixed" description="water mass commanded for a climb and at the surface">
      <Real unit="kg" min="0" start="0.56"/>
    </ScalarVariable>
    <!-- 5 --> <ScalarVariable name="cycles" valueReference="4" causality="parameter" variability="fixed" description="yos (dive-climb cycles) to fly; after the last climb the command stays light and the glider rises to the surface (0: no end)">
      <Real unit="1" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --> <ScalarVariable name="depth" valueReference="5" causality="input" variability="continuous" description="depth of the glider, the glider FMU's z">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --> <ScalarVariable name="ballast_command" valueReference="6" causality="output" variability="discrete" initial="calculated" description="commanded water mass, for the glider FMU's ballast_mass">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- 8 --> <ScalarVariable name="diving" valueReference="7" causality="output" variability="discrete" initial="calculated" description="1 while diving, 0 while climbing or at the surface">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 9 --> <ScalarVariable name="cycles_completed" valueReference="8" causality="output" variability="discrete" initial="calculated" description="yos completed: climbs through surface_depth">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 10 --> <ScalarVariable name="heading" valueReference="9" causality="input" variability="continuous" description="compass heading, the glider FMU's heading">
      <Real unit="rad" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 11 --> <ScalarVariable name="heading_rate" valueReference="10" causality="input" variability="continuous" description="rate of the heading, the glider FMU's turn_rate (positive to starboard)">
      <Real unit="rad/s" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 12 --> <ScalarVariable name="water_north" valueReference="11" causality="input" variability="continuous" description="position through the water, north (the glider FMU's water_north: its speed log and compass)">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 13 --> <ScalarVariable name="water_east" valueReference="12" causality="input" variability="continuous" description="position through the water, east (the glider FMU's water_east)">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 14 --> <ScalarVariable name="gps_north" valueReference="13" causality="input" variability="continuous" description="position over ground, north (the glider FMU's north), read only at the surface: the GPS fix">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 15 --> <ScalarVariable name="gps_east" valueReference="14" causality="input" variability="continuous" description="position over ground, east (the glider FMU's east), read only at the surface">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 16 --> <ScalarVariable name="heading_gain" valueReference="15" causality="parameter" variability="fixed" description="rudder per radian of heading error (Slocum's u_hd_fin_ap_gain)">
      <Real unit="1" start="1.5"/>
    </ScalarVariable>
    <!-- 17 --> <ScalarVariable name="heading_igain" valueReference="16" causality="parameter" variability="fixed" description="rudder per radian-second of integrated heading error (u_hd_fin_ap_igain)">
      <Real unit="1/s" start="0.02"/>
    </ScalarVariable>
    <!-- 18 --> <ScalarVariable name="heading_dgain" valueReference="17" causality="parameter" variability="fixed" description="rudder per rad/s of heading rate, negative to damp the turn (u_hd_fin_ap_dgain)">
      <Real unit="s" start="-4.0"/>
    </ScalarVariable>
    <!-- 19 --> <ScalarVariable name="rudder_max" valueReference="18" causality="parameter" variability="fixed" description="largest rudder command either way (x_fin_max)">
      <Real unit="rad" min="0" start="0.43"/>
    </ScalarVariable>
    <!-- 20 --> <ScalarVariable name="rudder_speed" valueReference="19" causality="parameter" variability="fixed" description="largest rate of the rudder command (f_fin_nominal_vel); must be positive">
      <Real unit="rad/s" min="0" start="0.0981"/>
    </ScalarVariable>
    <!-- 21 --> <ScalarVariable name="heading_deadband" valueReference="20" causality="parameter" variability="fixed" description="the rudder is held while the heading error is within this and the heading rate within heading_rate_deadband (u_heading_deadband)">
      <Real unit="rad" min="0" start="0.087"/>
    </ScalarVariable>
    <!-- 22 --> <ScalarVariable name="heading_rate_deadband" valueReference="21" causality="parameter" variability="fixed" description="see heading_deadband (u_heading_rate_deadband)">
      <Real unit="rad/s" min="0" start="0.0087"/>
    </ScalarVariable>
    <!-- 23 --> <ScalarVariable name="hardover_holdoff" valueReference="22" causality="parameter" variability="fixed" description="after the rudder command has been at rudder_max this long, the integral of the heading error is reset (u_hd_fin_ap_hardover_holdoff)">
      <Real unit="s" min="0" start="120.0"/>
    </ScalarVariable>
    <!-- 24 --> <ScalarVariable name="heading_hold" valueReference="23" causality="parameter" variability="fixed" description="1: with no waypoints, hold heading_setpoint; 0: with no waypoints, the rudder stays amidships">
      <Real unit="1" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 25 --> <ScalarVariable name="heading_setpoint" valueReference="24" causality="parameter" variability="fixed" description="compass heading held when heading_hold is 1 and there are no waypoints">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 26 --> <ScalarVariable name="current_correction" valueReference="25" causality="parameter" variability="fixed" description="1: the dead reckoning adds the current estimate and the heading to a waypoint corrects for it (u_use_current_correction)">
      <Real unit="1" min="0" start="1.0"/>
    </ScalarVariable>
    <!-- 27 --> <ScalarVariable name="current_north_start" valueReference="26" causality="parameter" variability="fixed" description="the current estimate before the first fix, north (m_water_vy of an earlier mission)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 28 --> <ScalarVariable name="current_east_start" valueReference="27" causality="parameter" variability="fixed" description="the current estimate before the first fix, east (m_water_vx)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 29 --> <ScalarVariable name="yos_per_segment" valueReference="28" causality="parameter" variability="fixed" description="yos after which the glider climbs to the surface for a GPS fix (0: it surfaces only when the mission ends)">
      <Real unit="1" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 30 --> <ScalarVariable name="segment_time" valueReference="29" causality="parameter" variability="fixed" description="time after the dive from the surface at which the glider climbs to the surface whatever its yos (0: no limit)">
      <Real unit="s" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 31 --> <ScalarVariable name="surface_interval" valueReference="30" causality="parameter" variability="fixed" description="time at the surface after the fix, drifting, before the next dive">
      <Real unit="s" min="0" start="300.0"/>
    </ScalarVariable>
    <!-- 32 --> <ScalarVariable name="gps_depth" valueReference="31" causality="parameter" variability="fixed" description="a climb to the surface ends, and the GPS fix is taken, when the depth is this or less">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <!-- 33 --> <ScalarVariable name="waypoint_count" valueReference="32" causality="parameter" variability="fixed" description="waypoints in use, 0 to 16 (0: no heading control unless heading_hold)">
      <Real unit="1" min="0" max="16" start="0.0"/>
    </ScalarVariable>
    <!-- 34 --> <ScalarVariable name="waypoint_north_1" valueReference="33" causality="parameter" variability="fixed" description="waypoint 1, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 35 --> <ScalarVariable name="waypoint_north_2" valueReference="34" causality="parameter" variability="fixed" description="waypoint 2, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 36 --> <ScalarVariable name="waypoint_north_3" valueReference="35" causality="parameter" variability="fixed" description="waypoint 3, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 37 --> <ScalarVariable name="waypoint_north_4" valueReference="36" causality="parameter" variability="fixed" description="waypoint 4, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 38 --> <ScalarVariable name="waypoint_north_5" valueReference="37" causality="parameter" variability="fixed" description="waypoint 5, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 39 --> <ScalarVariable name="waypoint_north_6" valueReference="38" causality="parameter" variability="fixed" description="waypoint 6, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 40 --> <ScalarVariable name="waypoint_north_7" valueReference="39" causality="parameter" variability="fixed" description="waypoint 7, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 41 --> <ScalarVariable name="waypoint_north_8" valueReference="40" causality="parameter" variability="fixed" description="waypoint 8, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 42 --> <ScalarVariable name="waypoint_north_9" valueReference="41" causality="parameter" variability="fixed" description="waypoint 9, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 43 --> <ScalarVariable name="waypoint_north_10" valueReference="42" causality="parameter" variability="fixed" description="waypoint 10, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 44 --> <ScalarVariable name="waypoint_north_11" valueReference="43" causality="parameter" variability="fixed" description="waypoint 11, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 45 --> <ScalarVariable name="waypoint_north_12" valueReference="44" causality="parameter" variability="fixed" description="waypoint 12, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 46 --> <ScalarVariable name="waypoint_north_13" valueReference="45" causality="parameter" variability="fixed" description="waypoint 13, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 47 --> <ScalarVariable name="waypoint_north_14" valueReference="46" causality="parameter" variability="fixed" description="waypoint 14, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 48 --> <ScalarVariable name="waypoint_north_15" valueReference="47" causality="parameter" variability="fixed" description="waypoint 15, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 49 --> <ScalarVariable name="waypoint_north_16" valueReference="48" causality="parameter" variability="fixed" description="waypoint 16, north of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 50 --> <ScalarVariable name="waypoint_east_1" valueReference="49" causality="parameter" variability="fixed" description="waypoint 1, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 51 --> <ScalarVariable name="waypoint_east_2" valueReference="50" causality="parameter" variability="fixed" description="waypoint 2, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 52 --> <ScalarVariable name="waypoint_east_3" valueReference="51" causality="parameter" variability="fixed" description="waypoint 3, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 53 --> <ScalarVariable name="waypoint_east_4" valueReference="52" causality="parameter" variability="fixed" description="waypoint 4, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 54 --> <ScalarVariable name="waypoint_east_5" valueReference="53" causality="parameter" variability="fixed" description="waypoint 5, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 55 --> <ScalarVariable name="waypoint_east_6" valueReference="54" causality="parameter" variability="fixed" description="waypoint 6, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 56 --> <ScalarVariable name="waypoint_east_7" valueReference="55" causality="parameter" variability="fixed" description="waypoint 7, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 57 --> <ScalarVariable name="waypoint_east_8" valueReference="56" causality="parameter" variability="fixed" description="waypoint 8, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 58 --> <ScalarVariable name="waypoint_east_9" valueReference="57" causality="parameter" variability="fixed" description="waypoint 9, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 59 --> <ScalarVariable name="waypoint_east_10" valueReference="58" causality="parameter" variability="fixed" description="waypoint 10, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 60 --> <ScalarVariable name="waypoint_east_11" valueReference="59" causality="parameter" variability="fixed" description="waypoint 11, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 61 --> <ScalarVariable name="waypoint_east_12" valueReference="60" causality="parameter" variability="fixed" description="waypoint 12, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 62 --> <ScalarVariable name="waypoint_east_13" valueReference="61" causality="parameter" variability="fixed" description="waypoint 13, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 63 --> <ScalarVariable name="waypoint_east_14" valueReference="62" causality="parameter" variability="fixed" description="waypoint 14, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 64 --> <ScalarVariable name="waypoint_east_15" valueReference="63" causality="parameter" variability="fixed" description="waypoint 15, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 65 --> <ScalarVariable name="waypoint_east_16" valueReference="64" causality="parameter" variability="fixed" description="waypoint 16, east of the start frame's origin">
      <Real unit="m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 66 --> <ScalarVariable name="waypoint_radius_1" valueReference="65" causality="parameter" variability="fixed" description="waypoint 1 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 67 --> <ScalarVariable name="waypoint_radius_2" valueReference="66" causality="parameter" variability="fixed" description="waypoint 2 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 68 --> <ScalarVariable name="waypoint_radius_3" valueReference="67" causality="parameter" variability="fixed" description="waypoint 3 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 69 --> <ScalarVariable name="waypoint_radius_4" valueReference="68" causality="parameter" variability="fixed" description="waypoint 4 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 70 --> <ScalarVariable name="waypoint_radius_5" valueReference="69" causality="parameter" variability="fixed" description="waypoint 5 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 71 --> <ScalarVariable name="waypoint_radius_6" valueReference="70" causality="parameter" variability="fixed" description="waypoint 6 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 72 --> <ScalarVariable name="waypoint_radius_7" valueReference="71" causality="parameter" variability="fixed" description="waypoint 7 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 73 --> <ScalarVariable name="waypoint_radius_8" valueReference="72" causality="parameter" variability="fixed" description="waypoint 8 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 74 --> <ScalarVariable name="waypoint_radius_9" valueReference="73" causality="parameter" variability="fixed" description="waypoint 9 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 75 --> <ScalarVariable name="waypoint_radius_10" valueReference="74" causality="parameter" variability="fixed" description="waypoint 10 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 76 --> <ScalarVariable name="waypoint_radius_11" valueReference="75" causality="parameter" variability="fixed" description="waypoint 11 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 77 --> <ScalarVariable name="waypoint_radius_12" valueReference="76" causality="parameter" variability="fixed" description="waypoint 12 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 78 --> <ScalarVariable name="waypoint_radius_13" valueReference="77" causality="parameter" variability="fixed" description="waypoint 13 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 79 --> <ScalarVariable name="waypoint_radius_14" valueReference="78" causality="parameter" variability="fixed" description="waypoint 14 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 80 --> <ScalarVariable name="waypoint_radius_15" valueReference="79" causality="parameter" variability="fixed" description="waypoint 15 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 81 --> <ScalarVariable name="waypoint_radius_16" valueReference="80" causality="parameter" variability="fixed" description="waypoint 16 is reached when the dead-reckoned position (at the surface, the fix) is this close; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 82 --> <ScalarVariable name="rudder_command" valueReference="81" causality="output" variability="discrete" initial="calculated" description="commanded rudder angle, for the glider FMU's rudder_angle (positive turns to starboard)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 83 --> <ScalarVariable name="mode" valueReference="82" causality="output" variability="discrete" initial="calculated" description="1 diving, 2 climbing, 0 at the surface">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 84 --> <ScalarVariable name="waypoint_index" valueReference="83" causality="output" variability="discrete" initial="calculated" description="the waypoint steered to, from 1; waypoint_count + 1 when the last is reached; 0 with no waypoints">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 85 --> <ScalarVariable name="heading_command" valueReference="84" causality="output" variability="discrete" initial="calculated" description="the heading the autopilot steers to (0 when it is off)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 86 --> <ScalarVariable name="dr_north" valueReference="85" causality="output" variability="discrete" initial="calculated" description="dead-reckoned position, north: the last fix plus the displacement through the water and the current estimate over the time since (the fix itself at the surface)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 87 --> <ScalarVariable name="dr_east" valueReference="86" causality="output" variability="discrete" initial="calculated" description="dead-reckoned position, east">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 88 --> <ScalarVariable name="current_north_estimate" valueReference="87" causality="output" variability="discrete" initial="calculated" description="northward current estimated from the last fix (Slocum's m_water_vy)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 89 --> <ScalarVariable name="current_east_estimate" valueReference="88" causality="output" variability="discrete" initial="calculated" description="eastward current estimated from the last fix (m_water_vx)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 90 --> <ScalarVariable name="surfacings" valueReference="89" causality="output" variability="discrete" initial="calculated" description="GPS fixes taken on reaching the surface">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 91 --> <ScalarVariable name="fix_error_north" valueReference="90" causality="output" variability="discrete" initial="calculated" description="the fix less the dead-reckoned position at the last surfacing, north">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 92 --> <ScalarVariable name="fix_error_east" valueReference="91" causality="output" variability="discrete" initial="calculated" description="the fix less the dead-reckoned position at the last surfacing, east">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 93 --> <ScalarVariable name="line_of_sight" valueReference="92" causality="parameter" variability="fixed" description="0: steer for the next waypoint from the dead-reckoned position (Slocum's waypoint homing); 1: follow the line from the previous waypoint (the launch for the first) to the next one (line-of-sight guidance: steer for the point lookahead ahead on the line)">
      <Real unit="1" min="0" max="1" start="0.0"/>
    </ScalarVariable>
    <!-- 94 --> <ScalarVariable name="lookahead" valueReference="93" causality="parameter" variability="fixed" description="with line_of_sight 1: how far ahead along the line the glider steers for, from its projection on it; must be positive">
      <Real unit="m" min="0" max="1000000000.0" start="50.0"/>
    </ScalarVariable>
    <!-- 95 --> <ScalarVariable name="cross_track_error" valueReference="94" causality="output" variability="discrete" initial="calculated" description="the dead-reckoned position's distance from the line of the leg steered (from the previous waypoint, or the launch, to the next), to starboard of it positive; 0 when no waypoint is steered to">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="" dependenciesKind=""/>
      <Unknown index="8" dependencies="" dependenciesKind=""/>
      <Unknown index="9" dependencies="" dependenciesKind=""/>
      <Unknown index="82" dependencies="" dependenciesKind=""/>
      <Unknown index="83" dependencies="" dependenciesKind=""/>
      <Unknown index="84" dependencies="" dependenciesKind=""/>
      <Unknown index="85" dependencies="" dependenciesKind=""/>
      <Unknown index="86" dependencies="" dependenciesKind=""/>
      <Unknown index="87" dependencies="" dependenciesKind=""/>
      <Unknown index="88" dependencies="" dependenciesKind=""/>
      <Unknown index="89" dependencies="" dependenciesKind=""/>
      <Unknown index="90" dependencies="" dependenciesKind=""/>
      <Unknown index="91" dependencies="" dependenciesKind=""/>
      <Unknown index="92" dependencies="" dependenciesKind=""/>
      <Unknown index="95" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="3 4 5"/>
      <Unknown index="8" dependencies="5"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies="33"/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies="27"/>
      <Unknown index="89" dependencies="28"/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="95" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
