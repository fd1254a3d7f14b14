<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="GearDyn" instantiationToken="{03a034c2-4e20-3b1d-4d41-11032a5cf75c}" description="Spur gear transmission with per-tooth profile deviations and a tooth-face fault (13 DOF)" version="0.7.0" generationTool="GearDyn 0.7.0 (Rust)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="GearDyn" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64Type name="s" unit="s"/>
    <Float64Type name="rad/s:rpm" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="m:mm" unit="m" displayUnit="mm"/>
    <Float64Type name="rad:deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="Pa:GPa" unit="Pa" displayUnit="GPa"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="N/m" unit="N/m"/>
    <Float64Type name="N.m/rad" unit="N.m/rad"/>
    <Float64Type name="m:um" unit="m" displayUnit="um"/>
    <Float64Type name="s:us" unit="s" displayUnit="us"/>
    <Float64Type name="Hz" unit="Hz"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="W" unit="W"/>
    <EnumerationType name="ContactModel">
      <Item name="unilateral" value="1" description="drive-flank contact, clearance 2b, back-flank contact; tip corners outside the path with mesh.corner_contact (the default)"/>
      <Item name="linear" value="2" description="k c for any sign, no backlash: the paper group's published simplification (pairs can pull)"/>
    </EnumerationType>
    <EnumerationType name="ProfileModel">
      <Item name="as_manufactured" value="1" description="gears that pass inspection as their grade (ISO 1328-1:2013): per-gear slope and form, per-tooth scatter, pitch and runout (the default)"/>
      <Item name="paper" value="2" description="every tooth at the grade's DIN 3962 values with its own form phase (the paper's model)"/>
    </EnumerationType>
    <EnumerationType name="DeviationLevel">
      <Item name="uniform" value="1" description="the gear's level uniform between the limits of grades Q-1 and Q (the default)"/>
      <Item name="top" value="2" description="the gear at the limit of its grade: its worst element at its tolerance"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: refused values and calls, failed steps"/>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logStatusDiscard" description="status requests that are not provided"/>
    <Category name="logAll" description="every call of note: instantiation, initialisation"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="4e-5"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="motor.speed" valueReference="1" description="motor (input shaft) speed, prescribed" causality="input" variability="continuous" declaredType="rad/s:rpm" min="-10000.0" max="10000.0" start="251.32741228718345"/>
    <Float64 name="brake.torque" valueReference="2" description="brake load torque on the output shaft (positive opposes rotation)" causality="input" variability="continuous" declaredType="N.m" min="-100000.0" max="100000.0" start="10.0"/>
    <Int32 name="pinion.teeth" valueReference="10" description="number of pinion teeth (driving gear)" causality="parameter" variability="fixed" initial="exact" min="5" max="1000" start="17"/>
    <Int32 name="gear.teeth" valueReference="11" description="number of gear teeth (driven gear)" causality="parameter" variability="fixed" initial="exact" min="5" max="1000" start="49"/>
    <Float64 name="module" valueReference="12" description="normal module" causality="parameter" variability="fixed" initial="exact" declaredType="m:mm" min="0.0001" max="0.1" start="0.0025"/>
    <Float64 name="face_width" valueReference="13" description="face width b" causality="parameter" variability="fixed" initial="exact" declaredType="m:mm" min="0.0001" max="1.0" start="0.015"/>
    <Float64 name="pressure_angle" valueReference="14" description="pressure angle alpha" causality="parameter" variability="fixed" initial="exact" declaredType="rad:deg" min="0.17453292519943295" max="0.6108652381980153" start="0.3490658503988659"/>
    <Float64 name="addendum_coefficient" valueReference="15" description="addendum h_a* (in modules)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="1.5" start="1.0"/>
    <Float64 name="dedendum_coefficient" valueReference="16" description="dedendum h_f* (in modules)" causality="parameter" variability="fixed" initial="exact" min="0.8" max="2.0" start="1.25"/>
    <Float64 name="fillet_radius_coefficient" valueReference="17" description="basic rack fillet radius rho_f* (in modules)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="0.5" start="0.38"/>
    <Float64 name="youngs_modulus" valueReference="18" description="Young's modulus E of both gears" causality="parameter" variability="fixed" initial="exact" declaredType="Pa:GPa" min="1000000000.0" max="1000000000000.0" start="210000000000.0"/>
    <Float64 name="poisson_ratio" valueReference="19" description="Poisson's ratio nu" causality="parameter" variability="fixed" initial="exact" min="0.0" max="0.49" start="0.3"/>
    <Float64 name="pinion.bore_radius" valueReference="20" description="pinion bore radius (fillet foundation)" causality="parameter" variability="fixed" initial="exact" declaredType="m:mm" min="0.0001" max="10.0" start="0.01"/>
    <Float64 name="gear.bore_radius" valueReference="21" description="gear bore radius (fillet foundation)" causality="parameter" variability="fixed" initial="exact" declaredType="m:mm" min="0.0001" max="10.0" start="0.01"/>
    <Float64 name="pinion.mass" valueReference="30" description="pinion mass" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-6" max="100000.0" start="0.21274238227146816"/>
    <Float64 name="gear.mass" valueReference="31" description="gear mass" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-6" max="100000.0" start="1.2795078815840062"/>
    <Float64 name="pinion.polar_inertia" valueReference="32" description="pinion polar moment of inertia" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="1e-12" max="10000.0" start="6e-5"/>
    <Float64 name="gear.polar_inertia" valueReference="33" description="gear polar moment of inertia" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="1e-12" max="10000.0" start="0.0026"/>
    <Float64 name="pinion.transverse_inertia" valueReference="34" description="pinion transverse moment of inertia (tilt)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="1e-12" max="10000.0" start="6.4e-5"/>
    <Float64 name="gear.transverse_inertia" valueReference="35" description="gear transverse moment of inertia (tilt)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="1e-12" max="10000.0" start="0.0014"/>
    <Float64 name="brake.inertia" valueReference="36" description="brake polar moment of inertia" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="1e-12" max="10000.0" start="0.0045"/>
    <Float64 name="pinion.bearing_stiffness" valueReference="37" description="pinion bearing stiffness, each of x, y, z" causality="parameter" variability="fixed" initial="exact" declaredType="N/m" min="1.0" max="1000000000000.0" start="190000000.0"/>
    <Float64 name="gear.bearing_stiffness" valueReference="38" description="gear bearing stiffness, each of x, y, z" causality="parameter" variability="fixed" initial="exact" declaredType="N/m" min="1.0" max="1000000000000.0" start="190000000.0"/>
    <Float64 name="pinion.tilt_stiffness" valueReference="39" description="pinion tilt stiffness, both axes" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" min="1.0" max="1000000000000.0" start="100000000.0"/>
    <Float64 name="gear.tilt_stiffness" valueReference="40" description="gear tilt stiffness, both axes" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" min="1.0" max="1000000000000.0" start="100000000.0"/>
    <Float64 name="pinion.shaft_stiffness" valueReference="41" description="input shaft torsional stiffness, motor to pinion" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" min="0.001" max="1000000000000.0" start="7900.0"/>
    <Float64 name="gear.shaft_stiffness" valueReference="42" description="output shaft torsional stiffness, gear to brake" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" min="0.001" max="1000000000000.0" start="1900.0"/>
    <Float64 name="damping_ratio" valueReference="43" description="modal damping ratio of every mode" causality="parameter" variability="fixed" initial="exact" min="0.0001" max="0.99" start="0.05"/>
    <Float64 name="mesh.half_backlash" valueReference="60" description="half the clearance between the flanks, b" causality="parameter" variability="fixed" initial="exact" declaredType="m:um" min="0.0" max="0.001" start="5e-5"/>
    <Enumeration name="mesh.contact_model" valueReference="61" description="contact law of a tooth pair (docs/model.md §5)" causality="parameter" variability="fixed" initial="exact" declaredType="ContactModel" min="1" max="2" start="1"/>
    <Boolean name="mesh.corner_contact" valueReference="69" description="tip-corner contact outside the path of contact (unilateral law; docs/model.md §5.1)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="pinion.grade" valueReference="62" description="precision grade of the pinion: ISO 1328-1:2013 class as manufactured, DIN 3962 grade in the paper model" causality="parameter" variability="fixed" initial="exact" min="1" max="12" start="10"/>
    <Int32 name="gear.grade" valueReference="63" description="precision grade of the gear: ISO 1328-1:2013 class as manufactured, DIN 3962 grade in the paper model" causality="parameter" variability="fixed" initial="exact" min="1" max="12" start="10"/>
    <Enumeration name="profile_model" valueReference="71" description="how the profile and pitch deviations are made (docs/model.md §3, §3.1)" causality="parameter" variability="fixed" initial="exact" declaredType="ProfileModel" min="1" max="2" start="1"/>
    <Enumeration name="deviation_level" valueReference="72" description="as manufactured: where the gear's deviations lie in its grade's window (docs/model-choices.md §3.1)" causality="parameter" variability="fixed" initial="exact" declaredType="DeviationLevel" min="1" max="2" start="1"/>
    <Boolean name="pitch_deviations" valueReference="73" description="as manufactured: single-pitch deviations and eccentricity on (false: teeth at their ideal positions)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <String name="pinion.measured_file" valueReference="74" description="measured-gear file of the pinion (docs/measured-gears.md; relative: in the FMU's resources); empty: drawn" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <String name="gear.measured_file" valueReference="75" description="measured-gear file of the gear (docs/measured-gears.md; relative: in the FMU's resources); empty: drawn" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <Float64 name="pinion.profile_cycles" valueReference="64" description="nominal sine cycles of the pinion profile form deviation" causality="parameter" variability="fixed" initial="exact" min="0.0" max="50.0" start="2.5"/>
    <Float64 name="gear.profile_cycles" valueReference="65" description="nominal sine cycles of the gear profile form deviation" causality="parameter" variability="fixed" initial="exact" min="0.0" max="50.0" start="3.5"/>
    <Float64 name="profile_scatter" valueReference="66" description="coefficient of variation of the per-tooth f_Ha, f_f, n" causality="parameter" variability="fixed" initial="exact" min="0.0" max="0.5" start="0.1"/>
    <Int32 name="roughness_points" valueReference="67" description="points of the per-tooth roughness along the flank" causality="parameter" variability="fixed" initial="exact" min="2" max="10000" start="50"/>
    <Boolean name="profile_errors" valueReference="68" description="profile deviations on (false: ideal involutes)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="roughness_spline" valueReference="70" description="roughness points joined by a natural cubic spline (false: straight lines, with slope jumps)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="fault.diameter" valueReference="80" description="diameter d of the cylindrical cut in the driven gear (0: healthy)" causality="parameter" variability="fixed" initial="exact" declaredType="m:mm" min="0.0" max="0.1" start="0.0"/>
    <Int32 name="fault.tooth" valueReference="81" description="faulty gear tooth (teeth numbered in the order they enter the mesh)" causality="parameter" variability="fixed" initial="exact" min="0" max="999" start="0"/>
    <Float64 name="fault.center_offset" valueReference="82" description="cut centre moved along the flank from the pitch point (arc length, + toward the tip)" causality="parameter" variability="fixed" initial="exact" declaredType="m:mm" min="-0.1" max="0.1" start="0.0"/>
    <Float64 name="fault.depth_ratio" valueReference="83" description="depth of the cut as a fraction of d (0.5: centre on the flank)" causality="parameter" variability="fixed" initial="exact" min="0.01" max="0.99" start="0.5"/>
    <Int32 name="seed" valueReference="84" description="seed of the gear pair's profile deviations (ChaCha8)" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="0"/>
    <Float64 name="solver.step" valueReference="85" description="internal fixed step of the integrator" causality="parameter" variability="fixed" initial="exact" declaredType="s:us" min="1e-9" max="0.001" start="8e-6"/>
    <Int32 name="solver.order" valueReference="86" description="order of the step between events: 3, or 2 (force linear over each step, the method of 0.1.0)" causality="parameter" variability="fixed" initial="exact" min="2" max="3" start="3"/>
    <Float64 name="solver.event_tolerance" valueReference="87" description="the rest of a step just split at a pair's contact change is not split again at a change of the same pair closer to its start than this fraction of its length (0: every event found is split, up to four a step, the method up to 0.5.0)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="0.5" start="0.05"/>
    <Float64 name="sa.settle_time" valueReference="90" description="settling time before the online synchronous average starts" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0" max="10000.0" start="0.3"/>
    <UInt64 name="sa.points_per_revolution" valueReference="91" description="points per gear revolution of the online synchronous average" causality="structuralParameter" variability="fixed" initial="exact" min="16" max="65536" start="1024"/>
    <Float64 name="sensor.sample_rate" valueReference="92" description="sensor sample rate; each sample is the mean acceleration over its period (0: the point value at every solver step, as up to 0.3.0)" causality="parameter" variability="fixed" initial="exact" declaredType="Hz" min="0.0" max="10000000.0" start="25000.0"/>
    <Float64 name="contact_ratio" valueReference="100" description="contact ratio eps = L / p_b" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="mesh.mean_stiffness" valueReference="101" description="mean mesh stiffness over a base pitch" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="N/m"/>
    <Float64 name="mesh.frequency" valueReference="102" description="mesh frequency at the start motor speed" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="Hz"/>
    <Float64 name="pinion.f_Ha" valueReference="103" description="nominal profile slope deviation of the pinion grade" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="pinion.f_f" valueReference="104" description="nominal profile form deviation of the pinion grade" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="pinion.Err" valueReference="105" description="nominal irregularity (standard deviation) of the pinion grade" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="gear.f_Ha" valueReference="106" description="nominal profile slope deviation of the gear grade" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="gear.f_f" valueReference="107" description="nominal profile form deviation of the gear grade" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="gear.Err" valueReference="108" description="nominal irregularity (standard deviation) of the gear grade" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Int32 name="pinion.inspected_grade" valueReference="109" description="ISO 1328-1:2013 class the pinion's inspection gives (13: beyond class 12; docs/model.md §3.1)" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Int32 name="gear.inspected_grade" valueReference="110" description="ISO 1328-1:2013 class the gear's inspection gives (13: beyond class 12; docs/model.md §3.1)" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="mesh.kinematic_error" valueReference="111" description="pair's unloaded transmission error at the mesh's scale (standard deviation over the hunting cycle; docs/model.md §3.1)" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="mesh.static_deflection" valueReference="112" description="static mesh deflection at the start brake torque: load / mean mesh stiffness" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m:um"/>
    <Float64 name="pinion.bearing_force_x" valueReference="200" description="spring force the pinion bearing takes, x" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="pinion.bearing_force_y" valueReference="201" description="spring force the pinion bearing takes, y" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="pinion.bearing_force_z" valueReference="202" description="spring force the pinion bearing takes, z" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="gear.bearing_force_x" valueReference="203" description="spring force the gear bearing takes, x" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="gear.bearing_force_y" valueReference="204" description="spring force the gear bearing takes, y" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="gear.bearing_force_z" valueReference="205" description="spring force the gear bearing takes, z" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="pinion.acceleration_x" valueReference="206" description="pinion acceleration, x" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="pinion.acceleration_y" valueReference="207" description="pinion acceleration, y" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="pinion.acceleration_z" valueReference="208" description="pinion acceleration, z" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="gear.acceleration_x" valueReference="209" description="gear acceleration, x" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="gear.acceleration_y" valueReference="210" description="gear acceleration, y" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="gear.acceleration_z" valueReference="211" description="gear acceleration, z" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="vibration.acceleration_x" valueReference="212" description="sum of both gears' accelerations, x (the sensor)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="vibration.acceleration_y" valueReference="213" description="sum of both gears' accelerations, y (the sensor)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="vibration.acceleration_z" valueReference="214" description="sum of both gears' accelerations, z (the sensor)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="mesh.contact_angle" valueReference="215" description="angle of the resultant mesh force to the pitch-circle tangent" causality="output" variability="continuous" initial="calculated" declaredType="rad:deg"/>
    <Float64 name="mesh.force" valueReference="216" description="sum of the pair forces (drive flank positive)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="mesh.stiffness" valueReference="217" description="stiffness of the pairs in contact now" causality="output" variability="continuous" initial="calculated" declaredType="N/m"/>
    <Float64 name="mesh.transmission_error" valueReference="218" description="dynamic transmission error r_bp phi_p - r_bg phi_g" causality="output" variability="continuous" initial="calculated" declaredType="m:um"/>
    <Int32 name="mesh.pairs_in_contact" valueReference="219" description="number of tooth pairs touching" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="mesh.in_contact" valueReference="220" description="any tooth pair touching" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="fault.displacement_error" valueReference="221" description="displacement error of the faulty pair now (0 out of mesh)" causality="output" variability="continuous" initial="calculated" declaredType="m:um"/>
    <Float64 name="fault.contact_angle" valueReference="228" description="geometric contact angle of the faulty pair (alpha out of mesh or healthy)" causality="output" variability="continuous" initial="calculated" declaredType="rad:deg"/>
    <Float64 name="pinion.angle" valueReference="222" description="accumulated pinion angle" causality="output" variability="continuous" initial="calculated" declaredType="rad:deg"/>
    <Float64 name="pinion.speed" valueReference="223" description="pinion speed" causality="output" variability="continuous" initial="calculated" declaredType="rad/s:rpm"/>
    <Float64 name="gear.angle" valueReference="224" description="accumulated gear angle" causality="output" variability="continuous" initial="calculated" declaredType="rad:deg"/>
    <Float64 name="gear.speed" valueReference="225" description="gear speed" causality="output" variability="continuous" initial="calculated" declaredType="rad/s:rpm"/>
    <Float64 name="brake.speed" valueReference="226" description="brake speed" causality="output" variability="continuous" initial="calculated" declaredType="rad/s:rpm"/>
    <Float64 name="motor.torque" valueReference="227" description="torque the motor delivers to the input shaft" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="damping.power" valueReference="229" description="power dissipated by the modal damping" causality="output" variability="continuous" initial="calculated" declaredType="W"/>
    <Int32 name="sa.revolutions" valueReference="230" description="whole gear revolutions in the online synchronous average" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="sa.rms" valueReference="231" description="RMS of the synchronous average of vibration.acceleration_y (gear revolution)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="sa.kurtosis" valueReference="232" description="kurtosis of the synchronous average" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.crest_factor" valueReference="233" description="crest factor of the synchronous average" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.fm0" valueReference="234" description="FM0: peak-to-peak over the sum of mesh-harmonic amplitudes" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.fm4" valueReference="235" description="FM4: kurtosis of the difference signal" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.m6a" valueReference="236" description="M6A: sixth normalised moment of the difference signal" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.m8a" valueReference="237" description="M8A: eighth normalised moment of the difference signal" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.energy_ratio" valueReference="238" description="energy ratio: RMS of the difference over RMS of the regular signal" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sa.contact_fraction" valueReference="239" description="fraction of the averaging window with the drive flank in contact (1: never separates)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sensor.time" valueReference="240" description="end of the latest sensor sample's period (0 before the first)" causality="output" variability="continuous" initial="calculated" declaredType="s"/>
    <Float64 name="sensor.angle" valueReference="241" description="gear angle of the latest sensor sample: the middle of its period" causality="output" variability="continuous" initial="calculated" declaredType="rad:deg"/>
    <Float64 name="sensor.acceleration" valueReference="242" description="latest sensor sample: vibration.acceleration_y averaged over its sample period (what the SA averages)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="sa.waveform" valueReference="300" description="online synchronous average of the sensor over the gear revolution, at its last whole revolution, sa.points_per_revolution points from the gear angle 0 (zeros before the first)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2">
      <Dimension valueReference="91"/>
    </Float64>
    <Float64 name="pinion.bearing_force" valueReference="301" description="spring force the pinion bearing takes (x, y, z)" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gear.bearing_force" valueReference="302" description="spring force the gear bearing takes (x, y, z)" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="pinion.acceleration" valueReference="303" description="pinion acceleration (x, y, z)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gear.acceleration" valueReference="304" description="gear acceleration (x, y, z)" causality="output" variability="continuous" initial="calculated" declaredType="m/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="vibration.acceleration" valueReference="305" description="sum of both gears' accelerations (x, y, z): the sensor" causality="output" variability="continuous" initial="calculated" declaredType="m/s2">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="200"/>
    <Output valueReference="201"/>
    <Output valueReference="202"/>
    <Output valueReference="203"/>
    <Output valueReference="204"/>
    <Output valueReference="205"/>
    <Output valueReference="206"/>
    <Output valueReference="207"/>
    <Output valueReference="208"/>
    <Output valueReference="209"/>
    <Output valueReference="210"/>
    <Output valueReference="211"/>
    <Output valueReference="212"/>
    <Output valueReference="213"/>
    <Output valueReference="214"/>
    <Output valueReference="215"/>
    <Output valueReference="216"/>
    <Output valueReference="217"/>
    <Output valueReference="218"/>
    <Output valueReference="219"/>
    <Output valueReference="220"/>
    <Output valueReference="221"/>
    <Output valueReference="228"/>
    <Output valueReference="222"/>
    <Output valueReference="223"/>
    <Output valueReference="224"/>
    <Output valueReference="225"/>
    <Output valueReference="226"/>
    <Output valueReference="227"/>
    <Output valueReference="229"/>
    <Output valueReference="230"/>
    <Output valueReference="231"/>
    <Output valueReference="232"/>
    <Output valueReference="233"/>
    <Output valueReference="234"/>
    <Output valueReference="235"/>
    <Output valueReference="236"/>
    <Output valueReference="237"/>
    <Output valueReference="238"/>
    <Output valueReference="239"/>
    <Output valueReference="240"/>
    <Output valueReference="241"/>
    <Output valueReference="242"/>
    <Output valueReference="300"/>
    <Output valueReference="301"/>
    <Output valueReference="302"/>
    <Output valueReference="303"/>
    <Output valueReference="304"/>
    <Output valueReference="305"/>
    <InitialUnknown valueReference="200"/>
    <InitialUnknown valueReference="201"/>
    <InitialUnknown valueReference="202"/>
    <InitialUnknown valueReference="203"/>
    <InitialUnknown valueReference="204"/>
    <InitialUnknown valueReference="205"/>
    <InitialUnknown valueReference="206"/>
    <InitialUnknown valueReference="207"/>
    <InitialUnknown valueReference="208"/>
    <InitialUnknown valueReference="209"/>
    <InitialUnknown valueReference="210"/>
    <InitialUnknown valueReference="211"/>
    <InitialUnknown valueReference="212"/>
    <InitialUnknown valueReference="213"/>
    <InitialUnknown valueReference="214"/>
    <InitialUnknown valueReference="215"/>
    <InitialUnknown valueReference="216"/>
    <InitialUnknown valueReference="217"/>
    <InitialUnknown valueReference="218"/>
    <InitialUnknown valueReference="219"/>
    <InitialUnknown valueReference="220"/>
    <InitialUnknown valueReference="221"/>
    <InitialUnknown valueReference="228"/>
    <InitialUnknown valueReference="222"/>
    <InitialUnknown valueReference="223"/>
    <InitialUnknown valueReference="224"/>
    <InitialUnknown valueReference="225"/>
    <InitialUnknown valueReference="226"/>
    <InitialUnknown valueReference="227"/>
    <InitialUnknown valueReference="229"/>
    <InitialUnknown valueReference="230"/>
    <InitialUnknown valueReference="231"/>
    <InitialUnknown valueReference="232"/>
    <InitialUnknown valueReference="233"/>
    <InitialUnknown valueReference="234"/>
    <InitialUnknown valueReference="235"/>
    <InitialUnknown valueReference="236"/>
    <InitialUnknown valueReference="237"/>
    <InitialUnknown valueReference="238"/>
    <InitialUnknown valueReference="239"/>
    <InitialUnknown valueReference="240"/>
    <InitialUnknown valueReference="241"/>
    <InitialUnknown valueReference="242"/>
    <InitialUnknown valueReference="300"/>
    <InitialUnknown valueReference="301"/>
    <InitialUnknown valueReference="302"/>
    <InitialUnknown valueReference="303"/>
    <InitialUnknown valueReference="304"/>
    <InitialUnknown valueReference="305"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
  </ModelStructure>
</fmiModelDescription>
