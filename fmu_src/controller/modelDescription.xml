<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BallastController"
  guid="{9d3e7a52-61c4-4b8f-8e2a-0c5f4d1b7e93}"
  description="Depth-inflection controller of an underwater glider: commands the heavy water mass until the target depth, then the light one until the near-surface depth, for a number of cycles"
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
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="calls that returned fmi2Error"/>
    <Category name="logAll" description="every inflection"/>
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
    <!-- 4 --> <ScalarVariable name="light_mass" valueReference="3" causality="parameter" variability="fixed" description="water mass commanded for a climb">
      <Real unit="kg" min="0" start="0.56"/>
    </ScalarVariable>
    <!-- 5 --> <ScalarVariable name="cycles" valueReference="4" causality="parameter" variability="fixed" description="dive-climb cycles to fly; after the last climb the command stays light (0: no end)">
      <Real unit="1" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --> <ScalarVariable name="depth" valueReference="5" causality="input" variability="continuous" description="depth of the glider, the glider FMU's z">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --> <ScalarVariable name="ballast_command" valueReference="6" causality="output" variability="discrete" initial="calculated" description="commanded water mass, for the glider FMU's ballast_mass">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- 8 --> <ScalarVariable name="diving" valueReference="7" causality="output" variability="discrete" initial="calculated" description="1 while diving, 0 while climbing">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 9 --> <ScalarVariable name="cycles_completed" valueReference="8" causality="output" variability="discrete" initial="calculated" description="climbs completed at the near-surface depth">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="" dependenciesKind=""/>
      <Unknown index="8" dependencies="" dependenciesKind=""/>
      <Unknown index="9" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="3 4 5"/>
      <Unknown index="8" dependencies="5"/>
      <Unknown index="9" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
