<?xml version="1.0" encoding="UTF-8"?>
<!-- In the style of Dymola 2024x: xmlns:xsi on the root, structured names, SI unit and type
     definitions with display units, both interfaces, aliases sharing a value reference,
     VendorAnnotations and a full ModelStructure. Written for the runner's tests. -->
<fmiModelDescription
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  fmiVersion="2.0"
  modelName="RigLib.Actuators.ServoCylinder"
  guid="{6d1f4c2e-93aa-4a1b-8c57-0e2f3b9d7a11}"
  description="Servo-hydraulic cylinder with mass load"
  version="1.3"
  generationTool="Dymola Version 2024x (64-bit), 2023-10-06"
  generationDateAndTime="2026-03-02T09:14:55Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange
    modelIdentifier="RigLib_Actuators_ServoCylinder"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <CoSimulation
    modelIdentifier="RigLib_Actuators_ServoCylinder"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true">
    <SourceFiles>
      <File name="all.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Modelica.Units.SI.Position">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.Mass">
      <Real quantity="Mass" unit="kg" min="0.0"/>
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logDynamicStateSelection"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" tolerance="0.0001"/>
  <VendorAnnotations>
    <Tool name="Dymola">
      <Settings simulationTool="Dymola" translatedBy="a user"/>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- Index for next variable = 1 -->
    <ScalarVariable name="x_ref" valueReference="352321536" description="Commanded piston position" causality="input">
      <Real declaredType="Modelica.Units.SI.Position" start="0.0"/>
    </ScalarVariable>
    <!-- Index for next variable = 2 -->
    <ScalarVariable name="x" valueReference="335544320" description="Piston position" causality="output" initial="exact">
      <Real declaredType="Modelica.Units.SI.Position" start="0.0" displayUnit="mm"/>
    </ScalarVariable>
    <!-- Index for next variable = 3 -->
    <ScalarVariable name="piston.s" valueReference="335544320" description="Alias of x">
      <Real declaredType="Modelica.Units.SI.Position" displayUnit="mm"/>
    </ScalarVariable>
    <!-- Index for next variable = 4 -->
    <ScalarVariable name="v" valueReference="33554432" causality="local" initial="exact">
      <Real declaredType="Modelica.Units.SI.Velocity" start="0.0"/>
    </ScalarVariable>
    <!-- Index for next variable = 5 -->
    <ScalarVariable name="der(x)" valueReference="587202560">
      <Real unit="m/s" derivative="2"/>
    </ScalarVariable>
    <!-- Index for next variable = 6 -->
    <ScalarVariable name="der(v)" valueReference="587202561">
      <Real derivative="4"/>
    </ScalarVariable>
    <!-- Index for next variable = 7 -->
    <ScalarVariable name="F" valueReference="335544321" description="Cylinder force" causality="output">
      <Real declaredType="Modelica.Units.SI.Force" displayUnit="kN"/>
    </ScalarVariable>
    <!-- Index for next variable = 8 -->
    <ScalarVariable name="mass" valueReference="16777216" description="Moving mass" causality="parameter" variability="fixed">
      <Real declaredType="Modelica.Units.SI.Mass" start="250"/>
    </ScalarVariable>
    <!-- Index for next variable = 9 -->
    <ScalarVariable name="load.m" valueReference="16777216" description="Alias of mass" variability="fixed" initial="calculated">
      <Real declaredType="Modelica.Units.SI.Mass"/>
    </ScalarVariable>
    <!-- Index for next variable = 10 -->
    <ScalarVariable name="k_servo" valueReference="16777217" causality="parameter" variability="tunable">
      <Real declaredType="Modelica.Units.SI.TranslationalSpringConstant" start="2.5E6"/>
    </ScalarVariable>
    <!-- Index for next variable = 11 -->
    <ScalarVariable name="nModes" valueReference="16777218" causality="parameter" variability="fixed">
      <Integer start="2" min="1" max="8"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2" dependenciesKind="fixed"/>
      <Unknown index="7" dependencies="1 2 4" dependenciesKind="dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="5" dependencies="4" dependenciesKind="fixed"/>
      <Unknown index="6" dependencies="1 2 4" dependenciesKind="dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="6" dependencies="1 2 4 8 10"/>
      <Unknown index="7" dependencies="1 2 4 8 10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
