<?xml version="1.0" encoding="ISO-8859-1"?>
<!-- In the style of Simcenter Amesim: xsi:noNamespaceSchemaLocation on the root and
     <Annotations> inside <ScalarVariable>, with tool-specific content. Written for the
     runner's tests. -->
<fmiModelDescription xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="fmi2ModelDescription.xsd"
  fmiVersion="2.0" modelName="valve_actuator_" guid="{2f7e4d61-5b3a-4c29-8e10-a94b6c7d2e58}"
  description="Proportional valve and actuator" author="test author" version="1.0"
  generationTool="Simcenter Amesim 2404" generationDateAndTime="2026-02-11T08:30:00Z"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="valve_actuator_" needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false"
    maxOutputDerivativeOrder="0" canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="true" canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="spool_command" valueReference="0" description="Valve spool command"
      causality="input" variability="continuous">
      <Real start="0" min="-1" max="1"/>
      <Annotations>
        <Tool name="Amesim">
          <AmesimVariable submodel="PV000-1" port="3" unit="null" title="spool command"/>
        </Tool>
      </Annotations>
    </ScalarVariable>
    <ScalarVariable name="rod_displacement" valueReference="1" description="Rod displacement"
      causality="output" variability="continuous" initial="calculated">
      <Real/>
      <Annotations>
        <Tool name="Amesim">
          <AmesimVariable submodel="HJ000-1" port="2" unit="m" title="rod displacement"/>
        </Tool>
      </Annotations>
    </ScalarVariable>
    <ScalarVariable name="supply_pressure" valueReference="2" causality="parameter"
      variability="tunable" initial="exact">
      <Real start="2.1e7"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
