<?xml version="1.0" encoding="UTF-8"?>
<!-- In the style of a Simulink export: a modelIdentifier with a hyphen and a dot (not a C
     identifier, but the binary loads by file name), generation date, tunable parameters with
     units, no TypeDefinitions. Written for the runner's tests.
     warning: CoSimulation modelIdentifier "rig-controller.v2" is not a C identifier -->
<fmiModelDescription fmiVersion="2.0" modelName="rig-controller.v2" guid="{c41e9a70-6b58-4d23-a7f1-03e8b2d95c64}"
  generationTool="Simulink (R2024b)" generationDateAndTime="2026-04-08T11:45:02Z" variableNamingConvention="flat"
  version="2.0" description="Rig controller plant" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="rig-controller.v2" canHandleVariableCommunicationStepSize="false"
    canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.0005"/>
  <ModelVariables>
    <ScalarVariable name="Command" valueReference="0" causality="input" variability="continuous" description="Displacement command">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="Feedback" valueReference="1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="Kp" valueReference="2" causality="parameter" variability="tunable" initial="exact">
      <Real start="12.5" unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 3"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
