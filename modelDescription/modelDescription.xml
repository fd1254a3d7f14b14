<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="GearDyn" guid="{ad0ca66d-87e3-f025-dadb-8685c6a76b80}" description="Spur gear transmission with per-tooth profile deviations and a tooth-face fault (13 DOF)" version="0.7.0" generationTool="GearDyn 0.7.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="GearDyn" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
      <DisplayUnit name="um" factor="1000000.0"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
      <DisplayUnit name="g" factor="0.10197162129779283"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/um" factor="1e-6"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="GPa" factor="1e-9"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0"/>
      <DisplayUnit name="us" factor="1000000.0"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="ContactModel">
      <Enumeration>
        <Item name="unilateral" value="1" description="drive-flank contact, clearance 2b, back-flank contact; tip corners outside the path with mesh.corner_contact (the default)"/>
        <Item name="linear" value="2" description="k c for any sign, no backlash: the paper group's published simplification (pairs can pull)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ProfileModel">
      <Enumeration>
        <Item name="as_manufactured" value="1" description="gears that pass inspection as their grade (ISO 1328-1:2013): per-gear slope and form, per-tooth scatter, pitch and runout (the default)"/>
        <Item name="paper" value="2" description="every tooth at the grade's DIN 3962 values with its own form phase (the paper's model)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="DeviationLevel">
      <Enumeration>
        <Item name="uniform" value="1" description="the gear's level uniform between the limits of grades Q-1 and Q (the default)"/>
        <Item name="top" value="2" description="the gear at the limit of its grade: its worst element at its tolerance"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused values and calls, failed steps"/>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logStatusDiscard" description="status requests that are not provided"/>
    <Category name="logAll" description="every call of note: instantiation, initialisation"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="4e-5"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="motor.speed" valueReference="1" description="motor (input shaft) speed, prescribed" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-10000.0" max="10000.0" start="251.32741228718345"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="brake.torque" valueReference="2" description="brake load torque on the output shaft (positive opposes rotation)" causality="input" variability="continuous">
      <Real unit="N.m" min="-100000.0" max="100000.0" start="10.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="pinion.teeth" valueReference="10" description="number of pinion teeth (driving gear)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="5" max="1000" start="17"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="gear.teeth" valueReference="11" description="number of gear teeth (driven gear)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="5" max="1000" start="49"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="module" valueReference="12" description="normal module" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0001" max="0.1" start="0.0025"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="face_width" valueReference="13" description="face width b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0001" max="1.0" start="0.015"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="pressure_angle" valueReference="14" description="pressure angle alpha" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.17453292519943295" max="0.6108652381980153" start="0.3490658503988659"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="addendum_coefficient" valueReference="15" description="addendum h_a* (in modules)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.5" max="1.5" start="1.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="dedendum_coefficient" valueReference="16" description="dedendum h_f* (in modules)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.8" max="2.0" start="1.25"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="fillet_radius_coefficient" valueReference="17" description="basic rack fillet radius rho_f* (in modules)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="0.5" start="0.38"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="youngs_modulus" valueReference="18" description="Young's modulus E of both gears" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="GPa" min="1000000000.0" max="1000000000000.0" start="210000000000.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="poisson_ratio" valueReference="19" description="Poisson's ratio nu" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="0.49" start="0.3"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="pinion.bore_radius" valueReference="20" description="pinion bore radius (fillet foundation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0001" max="10.0" start="0.01"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="gear.bore_radius" valueReference="21" description="gear bore radius (fillet foundation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0001" max="10.0" start="0.01"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="pinion.mass" valueReference="30" description="pinion mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-6" max="100000.0" start="0.21274238227146816"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="gear.mass" valueReference="31" description="gear mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-6" max="100000.0" start="1.2795078815840062"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="pinion.polar_inertia" valueReference="32" description="pinion polar moment of inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" max="10000.0" start="6e-5"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="gear.polar_inertia" valueReference="33" description="gear polar moment of inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" max="10000.0" start="0.0026"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="pinion.transverse_inertia" valueReference="34" description="pinion transverse moment of inertia (tilt)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" max="10000.0" start="6.4e-5"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="gear.transverse_inertia" valueReference="35" description="gear transverse moment of inertia (tilt)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" max="10000.0" start="0.0014"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="brake.inertia" valueReference="36" description="brake polar moment of inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" max="10000.0" start="0.0045"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="pinion.bearing_stiffness" valueReference="37" description="pinion bearing stiffness, each of x, y, z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="1.0" max="1000000000000.0" start="190000000.0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="gear.bearing_stiffness" valueReference="38" description="gear bearing stiffness, each of x, y, z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="1.0" max="1000000000000.0" start="190000000.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="pinion.tilt_stiffness" valueReference="39" description="pinion tilt stiffness, both axes" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="1.0" max="1000000000000.0" start="100000000.0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="gear.tilt_stiffness" valueReference="40" description="gear tilt stiffness, both axes" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="1.0" max="1000000000000.0" start="100000000.0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="pinion.shaft_stiffness" valueReference="41" description="input shaft torsional stiffness, motor to pinion" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.001" max="1000000000000.0" start="7900.0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="gear.shaft_stiffness" valueReference="42" description="output shaft torsional stiffness, gear to brake" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.001" max="1000000000000.0" start="1900.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="damping_ratio" valueReference="43" description="modal damping ratio of every mode" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0001" max="0.99" start="0.05"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="mesh.half_backlash" valueReference="60" description="half the clearance between the flanks, b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" min="0.0" max="0.001" start="5e-5"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="mesh.contact_model" valueReference="61" description="contact law of a tooth pair (docs/model.md §5)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ContactModel" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="mesh.corner_contact" valueReference="69" description="tip-corner contact outside the path of contact (unilateral law; docs/model.md §5.1)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="pinion.grade" valueReference="62" description="precision grade of the pinion: ISO 1328-1:2013 class as manufactured, DIN 3962 grade in the paper model" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="12" start="10"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="gear.grade" valueReference="63" description="precision grade of the gear: ISO 1328-1:2013 class as manufactured, DIN 3962 grade in the paper model" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="12" start="10"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="profile_model" valueReference="71" description="how the profile and pitch deviations are made (docs/model.md §3, §3.1)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ProfileModel" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="deviation_level" valueReference="72" description="as manufactured: where the gear's deviations lie in its grade's window (docs/model-choices.md §3.1)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="DeviationLevel" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="pitch_deviations" valueReference="73" description="as manufactured: single-pitch deviations and eccentricity on (false: teeth at their ideal positions)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="pinion.measured_file" valueReference="74" description="measured-gear file of the pinion (docs/measured-gears.md; relative: in the FMU's resources); empty: drawn" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="gear.measured_file" valueReference="75" description="measured-gear file of the gear (docs/measured-gears.md; relative: in the FMU's resources); empty: drawn" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="pinion.profile_cycles" valueReference="64" description="nominal sine cycles of the pinion profile form deviation" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="50.0" start="2.5"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="gear.profile_cycles" valueReference="65" description="nominal sine cycles of the gear profile form deviation" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="50.0" start="3.5"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="profile_scatter" valueReference="66" description="coefficient of variation of the per-tooth f_Ha, f_f, n" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="0.5" start="0.1"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="roughness_points" valueReference="67" description="points of the per-tooth roughness along the flank" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="10000" start="50"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="profile_errors" valueReference="68" description="profile deviations on (false: ideal involutes)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="roughness_spline" valueReference="70" description="roughness points joined by a natural cubic spline (false: straight lines, with slope jumps)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="fault.diameter" valueReference="80" description="diameter d of the cylindrical cut in the driven gear (0: healthy)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="fault.tooth" valueReference="81" description="faulty gear tooth (teeth numbered in the order they enter the mesh)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="999" start="0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="fault.center_offset" valueReference="82" description="cut centre moved along the flank from the pitch point (arc length, + toward the tip)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.1" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="fault.depth_ratio" valueReference="83" description="depth of the cut as a fraction of d (0.5: centre on the flank)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="0.99" start="0.5"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="seed" valueReference="84" description="seed of the gear pair's profile deviations (ChaCha8)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="solver.step" valueReference="85" description="internal fixed step of the integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="us" min="1e-9" max="0.001" start="8e-6"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="solver.order" valueReference="86" description="order of the step between events: 3, or 2 (force linear over each step, the method of 0.1.0)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="3" start="3"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="solver.event_tolerance" valueReference="87" description="the rest of a step just split at a pair's contact change is not split again at a change of the same pair closer to its start than this fraction of its length (0: every event found is split, up to four a step, the method up to 0.5.0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="0.5" start="0.05"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="sa.settle_time" valueReference="90" description="settling time before the online synchronous average starts" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10000.0" start="0.3"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="sa.points_per_revolution" valueReference="91" description="points per gear revolution of the online synchronous average" causality="parameter" variability="fixed" initial="exact">
      <Integer min="16" max="65536" start="1024"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="sensor.sample_rate" valueReference="92" description="sensor sample rate; each sample is the mean acceleration over its period (0: the point value at every solver step, as up to 0.3.0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" max="10000000.0" start="25000.0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="contact_ratio" valueReference="100" description="contact ratio eps = L / p_b" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="mesh.mean_stiffness" valueReference="101" description="mean mesh stiffness over a base pitch" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="mesh.frequency" valueReference="102" description="mesh frequency at the start motor speed" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="pinion.f_Ha" valueReference="103" description="nominal profile slope deviation of the pinion grade" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="pinion.f_f" valueReference="104" description="nominal profile form deviation of the pinion grade" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="pinion.Err" valueReference="105" description="nominal irregularity (standard deviation) of the pinion grade" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="gear.f_Ha" valueReference="106" description="nominal profile slope deviation of the gear grade" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="gear.f_f" valueReference="107" description="nominal profile form deviation of the gear grade" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="gear.Err" valueReference="108" description="nominal irregularity (standard deviation) of the gear grade" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="pinion.inspected_grade" valueReference="109" description="ISO 1328-1:2013 class the pinion's inspection gives (13: beyond class 12; docs/model.md §3.1)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="gear.inspected_grade" valueReference="110" description="ISO 1328-1:2013 class the gear's inspection gives (13: beyond class 12; docs/model.md §3.1)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="mesh.kinematic_error" valueReference="111" description="pair's unloaded transmission error at the mesh's scale (standard deviation over the hunting cycle; docs/model.md §3.1)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="mesh.static_deflection" valueReference="112" description="static mesh deflection at the start brake torque: load / mean mesh stiffness" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="pinion.bearing_force_x" valueReference="200" description="spring force the pinion bearing takes, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="pinion.bearing_force_y" valueReference="201" description="spring force the pinion bearing takes, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="pinion.bearing_force_z" valueReference="202" description="spring force the pinion bearing takes, z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="gear.bearing_force_x" valueReference="203" description="spring force the gear bearing takes, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="gear.bearing_force_y" valueReference="204" description="spring force the gear bearing takes, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="gear.bearing_force_z" valueReference="205" description="spring force the gear bearing takes, z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="pinion.acceleration_x" valueReference="206" description="pinion acceleration, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="pinion.acceleration_y" valueReference="207" description="pinion acceleration, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="pinion.acceleration_z" valueReference="208" description="pinion acceleration, z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="gear.acceleration_x" valueReference="209" description="gear acceleration, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="gear.acceleration_y" valueReference="210" description="gear acceleration, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="gear.acceleration_z" valueReference="211" description="gear acceleration, z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="vibration.acceleration_x" valueReference="212" description="sum of both gears' accelerations, x (the sensor)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="vibration.acceleration_y" valueReference="213" description="sum of both gears' accelerations, y (the sensor)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="vibration.acceleration_z" valueReference="214" description="sum of both gears' accelerations, z (the sensor)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="mesh.contact_angle" valueReference="215" description="angle of the resultant mesh force to the pitch-circle tangent" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="mesh.force" valueReference="216" description="sum of the pair forces (drive flank positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="mesh.stiffness" valueReference="217" description="stiffness of the pairs in contact now" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="mesh.transmission_error" valueReference="218" description="dynamic transmission error r_bp phi_p - r_bg phi_g" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="mesh.pairs_in_contact" valueReference="219" description="number of tooth pairs touching" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="mesh.in_contact" valueReference="220" description="any tooth pair touching" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="fault.displacement_error" valueReference="221" description="displacement error of the faulty pair now (0 out of mesh)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="fault.contact_angle" valueReference="228" description="geometric contact angle of the faulty pair (alpha out of mesh or healthy)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="pinion.angle" valueReference="222" description="accumulated pinion angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="pinion.speed" valueReference="223" description="pinion speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="gear.angle" valueReference="224" description="accumulated gear angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="gear.speed" valueReference="225" description="gear speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="brake.speed" valueReference="226" description="brake speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="motor.torque" valueReference="227" description="torque the motor delivers to the input shaft" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="damping.power" valueReference="229" description="power dissipated by the modal damping" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="sa.revolutions" valueReference="230" description="whole gear revolutions in the online synchronous average" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="sa.rms" valueReference="231" description="RMS of the synchronous average of vibration.acceleration_y (gear revolution)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="sa.kurtosis" valueReference="232" description="kurtosis of the synchronous average" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="sa.crest_factor" valueReference="233" description="crest factor of the synchronous average" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="sa.fm0" valueReference="234" description="FM0: peak-to-peak over the sum of mesh-harmonic amplitudes" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="sa.fm4" valueReference="235" description="FM4: kurtosis of the difference signal" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="sa.m6a" valueReference="236" description="M6A: sixth normalised moment of the difference signal" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="sa.m8a" valueReference="237" description="M8A: eighth normalised moment of the difference signal" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="sa.energy_ratio" valueReference="238" description="energy ratio: RMS of the difference over RMS of the regular signal" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="sa.contact_fraction" valueReference="239" description="fraction of the averaging window with the drive flank in contact (1: never separates)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="sensor.time" valueReference="240" description="end of the latest sensor sample's period (0 before the first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="sensor.angle" valueReference="241" description="gear angle of the latest sensor sample: the middle of its period" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="sensor.acceleration" valueReference="242" description="latest sensor sample: vibration.acceleration_y averaged over its sample period (what the SA averages)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
