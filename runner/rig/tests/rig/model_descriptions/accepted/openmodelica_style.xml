<?xml version="1.0" encoding="UTF-8"?>
<!-- In the style of OpenModelica 1.22: xmlns:xsi, index comments, many log categories,
     CoSimulation and ModelExchange, a calculated parameter, a Boolean and an Integer output.
     Written for the runner's tests. -->
<fmiModelDescription
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  fmiVersion="2.0"
  modelName="QuarterCarRig"
  guid="{8a3b0f57-1c2d-4e6f-9a8b-7c6d5e4f3a21}"
  description=""
  generationTool="OpenModelica Compiler OMCompiler v1.22.1"
  generationDateAndTime="2026-01-20T16:02:11Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="1">
  <ModelExchange
    modelIdentifier="QuarterCarRig">
    <SourceFiles>
      <File name="QuarterCarRig.c"/>
      <File name="QuarterCarRig_functions.c"/>
    </SourceFiles>
  </ModelExchange>
  <CoSimulation
    modelIdentifier="QuarterCarRig"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously = "false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false">
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="logEvents" />
    <Category name="logSingularLinearSystems" description="logSingularLinearSystems" />
    <Category name="logNonlinearSystems" description="logNonlinearSystems" />
    <Category name="logDynamicStateSelection" description="logDynamicStateSelection" />
    <Category name="logStatusWarning" description="logStatusWarning" />
    <Category name="logStatusDiscard" description="logStatusDiscard" />
    <Category name="logStatusError" description="logStatusError" />
    <Category name="logStatusFatal" description="logStatusFatal" />
    <Category name="logStatusPending" description="logStatusPending" />
    <Category name="logAll" description="logAll" />
    <Category name="logFmi2Call" description="logFmi2Call" />
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="4.0" tolerance="1e-06" stepSize="0.002"/>
  <ModelVariables>
  <!-- Index of variable = "1" -->
  <ScalarVariable
    name="z_body"
    valueReference="0"
    initial="exact">
    <Real start="0.0"/>
  </ScalarVariable>
  <!-- Index of variable = "2" -->
  <ScalarVariable
    name="der(z_body)"
    valueReference="1"
    >
    <Real derivative="1"/>
  </ScalarVariable>
  <!-- Index of variable = "3" -->
  <ScalarVariable
    name="road"
    valueReference="2"
    description="Road profile"
    variability="continuous"
    causality="input"
    >
    <Real start="0.0" unit="m"/>
  </ScalarVariable>
  <!-- Index of variable = "4" -->
  <ScalarVariable
    name="a_body"
    valueReference="3"
    variability="continuous"
    causality="output"
    initial="calculated">
    <Real unit="m/s2"/>
  </ScalarVariable>
  <!-- Index of variable = "5" -->
  <ScalarVariable
    name="m_body"
    valueReference="4"
    variability="fixed"
    causality="parameter"
    >
    <Real start="400.0" unit="kg"/>
  </ScalarVariable>
  <!-- Index of variable = "6" -->
  <ScalarVariable
    name="omega_n"
    valueReference="5"
    variability="fixed"
    causality="calculatedParameter"
    >
    <Real unit="rad/s"/>
  </ScalarVariable>
  <!-- Index of variable = "7" -->
  <ScalarVariable
    name="bumpStopHit"
    valueReference="0"
    variability="discrete"
    causality="output"
    initial="calculated">
    <Boolean/>
  </ScalarVariable>
  <!-- Index of variable = "8" -->
  <ScalarVariable
    name="hits"
    valueReference="0"
    variability="discrete"
    causality="output"
    initial="calculated">
    <Integer/>
  </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="1 3" dependenciesKind="dependent dependent" />
      <Unknown index="7" dependencies="1 3" dependenciesKind="dependent dependent" />
      <Unknown index="8" dependencies="" dependenciesKind="" />
    </Outputs>
    <Derivatives>
      <Unknown index="2" dependencies="1 3" dependenciesKind="dependent dependent" />
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 3 5" dependenciesKind="dependent dependent dependent" />
      <Unknown index="4" dependencies="1 3 5" dependenciesKind="dependent dependent dependent" />
      <Unknown index="6" dependencies="5" dependenciesKind="dependent" />
      <Unknown index="7" dependencies="1 3" dependenciesKind="dependent dependent" />
      <Unknown index="8" dependencies="" dependenciesKind="" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
