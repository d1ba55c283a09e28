<?xml version="1.0" encoding="utf-8"?>
<!-- Section 5.3 as an OSP system: the CyberShip II vessel FMU and the FTUO-ISMC
     controller FMU at 50 Hz, eta, nu from the vessel to the controller and tau back.
     Run by libcosim: python3 -m pytest bindings/fmu/tests/test_libcosim.py
     (after python3 bindings/fmu/build_fmu.py, which writes the FMUs this file names). -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.02</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="vessel" source="../../../target/fmu/AsvCyberShip2.fmu" stepSize="0.02">
      <InitialValues>
        <InitialValue variable="eta0[1]"><Real value="2.0"/></InitialValue>
        <InitialValue variable="eta0[2]"><Real value="1.0"/></InitialValue>
        <InitialValue variable="eta0[3]"><Real value="1.5707963267948966"/></InitialValue>
        <InitialValue variable="nu0[1]"><Real value="0.0"/></InitialValue>
        <InitialValue variable="nu0[2]"><Real value="0.0"/></InitialValue>
        <InitialValue variable="nu0[3]"><Real value="0.0"/></InitialValue>
        <InitialValue variable="max_step"><Real value="0.001"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="controller" source="../../../target/fmu/AsvFixedTimeController.fmu" stepSize="0.02">
      <InitialValues>
        <InitialValue variable="law"><Integer value="2"/></InitialValue>
        <InitialValue variable="observer"><Integer value="0"/></InitialValue>
        <InitialValue variable="timing"><Integer value="1"/></InitialValue>
        <InitialValue variable="own_reference"><Boolean value="true"/></InitialValue>
        <InitialValue variable="period"><Real value="0.02"/></InitialValue>
        <InitialValue variable="max_substep"><Real value="0.001"/></InitialValue>
        <InitialValue variable="eta_d0[1]"><Real value="1.0"/></InitialValue>
        <InitialValue variable="eta_d0[2]"><Real value="2.0"/></InitialValue>
        <InitialValue variable="eta_d0[3]"><Real value="0.7853981633974483"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="vessel" name="eta[1]"/>
      <Variable simulator="controller" name="eta[1]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="vessel" name="eta[2]"/>
      <Variable simulator="controller" name="eta[2]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="vessel" name="eta[3]"/>
      <Variable simulator="controller" name="eta[3]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="vessel" name="nu[1]"/>
      <Variable simulator="controller" name="nu[1]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="vessel" name="nu[2]"/>
      <Variable simulator="controller" name="nu[2]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="vessel" name="nu[3]"/>
      <Variable simulator="controller" name="nu[3]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="controller" name="tau[1]"/>
      <Variable simulator="vessel" name="tau[1]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="controller" name="tau[2]"/>
      <Variable simulator="vessel" name="tau[2]"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="controller" name="tau[3]"/>
      <Variable simulator="vessel" name="tau[3]"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
