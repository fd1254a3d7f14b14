//! The GearDyn FMU: the model behind the generic FMI layer (2.0 and 3.0). It maps the variable table
//! onto `Parameters`, `Inputs` and `Outputs`; the FMI layer never sees a gear.

pub mod variables;

use serde::{Deserialize, Serialize};

use crate::diagnostics::{indicators, Indicators, IntegratingSensor, OnlineSynchronousAverage, Sample};
use crate::model::simulation::BuildCache;
use crate::model::{Inputs, ParameterError, Parameters, Simulation, State};
use fmi_layer::global::Global;
use fmi_layer::{CoSimulation, ModelError, ModelInfo, Value, Values, VariableTable};
use variables::{ParamKind, ReadKind};

pub struct GearDynFmu {
    sim: Simulation,
    /// The sensor's clock and anti-aliasing (docs/model.md §9); None at sensor.sample_rate = 0,
    /// where the point value at every internal step is the sample (the definition up to 0.3.0).
    sensor: Option<IntegratingSensor>,
    /// The latest sample, published as sensor.time, sensor.angle and sensor.acceleration.
    last: Sample,
    /// Online synchronous average of the sensor's samples over the gear revolution, and its
    /// indicators at its last whole revolution.
    sa: OnlineSynchronousAverage,
    indicators: Indicators,
}

/// The FMU's evolving state by value: the model's, the sensor's and the online average's.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot {
    sim: State,
    sensor: Option<IntegratingSensor>,
    last: Sample,
    sa: OnlineSynchronousAverage,
    indicators: Indicators,
}

/// The indicators by their output names, from the variable table's `sa.*` rows.
fn named(i: &Indicators) -> Vec<(&'static str, f64)> {
    indices()
        .readings
        .iter()
        .filter_map(|(_, r)| match r.kind {
            ReadKind::Sa(f) => Some((r.name, f(i))),
            _ => None,
        })
        .collect()
}

/// One internal step into the sensor and the online average. The integrating sensor needs the
/// velocity, the point sampling of 0.3.0 the acceleration: each reads only its own.
fn observe(sim: &Simulation, sensor: &mut Option<IntegratingSensor>, last: &mut Sample, sa: &mut OnlineSynchronousAverage) {
    let (time, angle) = (sim.state().time, sim.gear_angle());
    match sensor {
        Some(s) => {
            let before = sa.revolutions();
            s.push(time, angle, sim.sensor_velocity(), |x| {
                sa.push(x.time, x.angle, x.value);
                *last = x;
            });
            // The contact fraction counts solver steps, whatever the sensor's clock.
            sa.count_flag(angle, sim.drive_contact(), before);
        }
        None => {
            let value = sim.sensor_acceleration();
            sa.push_flagged(time, angle, value, sim.drive_contact());
            *last = Sample { index: last.index + 1, time, angle, value };
        }
    }
}

struct Indices {
    params: Vec<(usize, variables::Param)>,
    readings: Vec<(usize, variables::Reading)>,
    motor_speed: usize,
    brake_torque: usize,
    sa_settle: usize,
    sa_points: usize,
    sensor_rate: usize,
}

static TABLE: Global<VariableTable> = Global::new();
static INDICES: Global<Indices> = Global::new();
/// The process's seed-independent tables: an importer that instantiates the FMU for seed after
/// seed of the same gears (a Monte Carlo study) builds them once. Freed at unload.
static BUILD_CACHE: BuildCache = BuildCache::new();

fn indices() -> &'static Indices {
    INDICES.get_or_init(|| {
        let t = GearDynFmu::table();
        Indices {
            params: variables::parameters().into_iter().map(|p| (t.index(p.name), p)).collect(),
            readings: variables::calculated().into_iter().chain(variables::outputs()).map(|r| (t.index(r.name), r)).collect(),
            motor_speed: t.index("motor.speed"),
            brake_torque: t.index("brake.torque"),
            sa_settle: t.index(variables::SA_SETTLE_TIME.0),
            sa_points: t.index(variables::SA_POINTS.0),
            sensor_rate: t.index(variables::SENSOR_RATE.0),
        }
    })
}

/// Parameters from the FMU's current values; an enumeration value that names no law is refused.
pub fn parameters_from(values: &Values) -> Result<Parameters, ParameterError> {
    let mut p = Parameters::set_a();
    for (i, param) in &indices().params {
        match &param.kind {
            ParamKind::Real(_, set) => set(&mut p, values.real(*i)),
            ParamKind::Integer(_, set) => set(&mut p, values.integer(*i)),
            ParamKind::Boolean(_, set) => set(&mut p, values.boolean(*i)),
            ParamKind::Enumeration(_, _, set) => set(&mut p, values.integer(*i))?,
            ParamKind::Text(_, set) => set(&mut p, values.string(*i).to_string()),
        }
    }
    Ok(p)
}

pub fn inputs_from(values: &Values) -> Inputs {
    let ix = indices();
    Inputs { motor_speed: values.real(ix.motor_speed), brake_torque: values.real(ix.brake_torque) }
}

/// Start values that turn the default (set A) into the given parameter set: `(name, value)` for
/// every parameter that differs, values as the FMU takes them (SI, integers, booleans).
pub fn start_values_for(p: &Parameters) -> Vec<(&'static str, Value)> {
    let a = Parameters::set_a();
    let mut out = vec![];
    for (_, param) in &indices().params {
        let (x, y) = match &param.kind {
            ParamKind::Real(get, _) => (Value::Real(get(p)), Value::Real(get(&a))),
            ParamKind::Integer(get, _) => (Value::Integer(get(p)), Value::Integer(get(&a))),
            ParamKind::Boolean(get, _) => (Value::Boolean(get(p)), Value::Boolean(get(&a))),
            ParamKind::Enumeration(_, get, _) => (Value::Integer(get(p)), Value::Integer(get(&a))),
            ParamKind::Text(get, _) => (Value::String(get(p)), Value::String(get(&a))),
        };
        if x != y {
            out.push((param.name, x));
        }
    }
    out
}

/// The set B start values as JSON (`{"name": value, ...}`), e.g. for fmpy's `start_values`.
pub fn set_b_json() -> String {
    let items: Vec<String> = start_values_for(&Parameters::set_b())
        .into_iter()
        .map(|(n, v)| {
            let text = match v {
                Value::Real(x) => format!("{x:?}"),
                Value::Integer(x) => x.to_string(),
                Value::Boolean(x) => x.to_string(),
                Value::String(s) => format!("{s:?}"),
            };
            format!("  \"{n}\": {text}")
        })
        .collect();
    format!("{{\n{}\n}}\n", items.join(",\n"))
}

impl GearDynFmu {
    /// Outputs and SA indicators into `values`, and with `calculated` the calculated parameters.
    fn publish_readings(&self, values: &mut Values, calculated: bool) {
        let o = self.sim.outputs();
        for (i, r) in &indices().readings {
            let v = match r.kind {
                ReadKind::Real(f) => Value::Real(f(&o)),
                ReadKind::Integer(f) => Value::Integer(f(&o)),
                ReadKind::Boolean(f) => Value::Boolean(f(&o)),
                ReadKind::Calculated(f) if calculated => Value::Real(f(&self.sim)),
                ReadKind::CalculatedInteger(f) if calculated => Value::Integer(f(&self.sim)),
                ReadKind::Calculated(_) | ReadKind::CalculatedInteger(_) => continue,
                ReadKind::Sa(f) => Value::Real(f(&self.indicators)),
                ReadKind::SaRevolutions => Value::Integer(self.sa.revolutions() as i32),
                ReadKind::SaContactFraction => Value::Real(self.sa.flag_fraction()),
                ReadKind::Sensor(f) => Value::Real(f(&self.last)),
            };
            values.set(*i, v);
        }
    }
}

/// A refused parameter keeps its name, value and allowed range for the layer's message.
fn model_error(e: ParameterError) -> ModelError {
    ModelError::OutOfRange { name: e.name, value: e.value, allowed: e.allowed, reason: e.reason }
}

impl CoSimulation for GearDynFmu {
    type Snapshot = Snapshot;

    fn info() -> &'static ModelInfo {
        &variables::INFO
    }

    fn table() -> &'static VariableTable {
        TABLE.get_or_init(|| VariableTable::owning(variables::rows()).with_arrays(&variables::ARRAYS))
    }

    fn build(values: &Values) -> Result<Self, ModelError> {
        Self::build_in(values, None)
    }

    fn build_in(values: &Values, resources: Option<&std::path::Path>) -> Result<Self, ModelError> {
        let mut params = parameters_from(values).map_err(model_error)?;
        // A relative measured-gear file is one packed into the FMU's resources.
        for file in [&mut params.pinion.measured_file, &mut params.gear.measured_file] {
            if let Some(dir) = resources.filter(|_| !file.is_empty() && std::path::Path::new(file.as_str()).is_relative()) {
                *file = dir.join(file.as_str()).to_string_lossy().into_owned();
            }
        }
        let ix = indices();
        // The SA must resolve the mesh harmonic (FM0 and the difference signal are built on it):
        // at least two points per mesh period.
        let (points, teeth) = (values.integer(ix.sa_points), params.gear.teeth);
        if (points as i64) < 2 * teeth as i64 {
            return Err(ModelError::OutOfRange {
                name: variables::SA_POINTS.0.into(),
                value: points.to_string(),
                allowed: format!(">= {} (2 x gear.teeth)", 2 * teeth as i64),
                reason: "the synchronous average must resolve the mesh harmonic".into(),
            });
        }
        let sim = Simulation::with_cache(params, inputs_from(values), &BUILD_CACHE).map_err(model_error)?;
        let sa = OnlineSynchronousAverage::new(values.integer(ix.sa_points) as usize, values.real(ix.sa_settle));
        let rate = values.real(ix.sensor_rate);
        if rate > 0.0 && rate < 1.0 {
            // Below 1 Hz a sensor is no sensor (and 1/rate overflows near the smallest doubles).
            return Err(ModelError::OutOfRange {
                name: variables::SENSOR_RATE.0.into(),
                value: format!("{rate}"),
                allowed: "0 (the point value at every solver step) or [1, 1e7] Hz".into(),
                reason: String::new(),
            });
        }
        let (time, angle) = (sim.state().time, sim.gear_angle());
        let sensor = (rate > 0.0).then(|| IntegratingSensor::new(rate, time, angle, sim.sensor_velocity()));
        let last = Sample { index: 0, time, angle, value: 0.0 };
        Ok(GearDynFmu { sim, sensor, last, sa, indicators: Indicators::default() })
    }

    fn publish(&self, values: &mut Values) {
        self.publish_readings(values, true);
    }

    fn publish_outputs(&self, values: &mut Values) {
        // The calculated parameters depend on the parameters only: fixed since the build.
        self.publish_readings(values, false);
    }

    fn do_step(&mut self, h: f64, values: &Values) -> Result<(), ModelError> {
        let before = self.sa.revolutions();
        let (sensor, last, sa) = (&mut self.sensor, &mut self.last, &mut self.sa);
        self.sim
            .advance_observed(h, inputs_from(values), |s| observe(s, sensor, last, sa))
            .map_err(|e| ModelError::StepFailed(e.to_string()))?;
        // Indicators change only with a new whole revolution: computed once per revolution.
        if self.sa.revolutions() != before {
            if let Some(avg) = self.sa.average() {
                let ind = indicators(&avg, self.sim.parameters().gear.teeth as usize);
                // Never a non-finite output with fmi2OK: a constant or overflowing average has
                // no moments.
                if let Some((name, x)) = named(&ind).into_iter().find(|(_, x)| !x.is_finite()) {
                    return Err(ModelError::StepFailed(format!(
                        "{name} = {x}: the synchronous average has no finite moments (constant or overflowing)"
                    )));
                }
                self.indicators = ind;
            }
        }
        Ok(())
    }

    fn read_array(&self, k: usize, out: &mut [f64]) {
        // The one array the model fills (the others are vectors of scalar rows).
        if k == variables::SA_WAVEFORM {
            match self.sa.average() {
                Some(avg) => out.iter_mut().zip(avg).for_each(|(o, a)| *o = a),
                None => out.fill(0.0),
            }
        }
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot { sim: *self.sim.state(), sensor: self.sensor.clone(), last: self.last, sa: self.sa.clone(), indicators: self.indicators }
    }

    unsafe fn unload() {
        // SAFETY: called once at unload (the caller's contract); nothing uses the tables after.
        unsafe {
            INDICES.free();
            TABLE.free();
        }
        BUILD_CACHE.clear();
    }

    fn restore(&mut self, s: &Snapshot) -> Result<(), ModelError> {
        // A state from bytes may be corrupt or crafted: check it all before changing anything.
        self.sim.check_state(&s.sim).map_err(ModelError::BadState)?;
        s.sa.check(self.sa.points()).map_err(ModelError::BadState)?;
        match (&s.sensor, &self.sensor) {
            (Some(a), Some(b)) => a.check(b.rate(), s.sim.time).map_err(ModelError::BadState)?,
            (None, None) => {}
            _ => return Err(ModelError::BadState("sensor in the state is not this instance's (sensor.sample_rate differs)".into())),
        }
        let l = &s.last;
        if !(l.time.is_finite() && l.angle.is_finite() && l.value.is_finite()) {
            return Err(ModelError::BadState("sensor sample in the state is not finite".into()));
        }
        for (name, x) in named(&s.indicators) {
            if !x.is_finite() {
                return Err(ModelError::BadState(format!("{name} = {x} in the state is not finite")));
            }
        }
        // The average itself must have finite moments, or the next revolution would publish
        // non-finite indicators (a crafted buffer can pass every other check).
        if let Some(avg) = s.sa.average() {
            let ind = indicators(&avg, self.sim.parameters().gear.teeth as usize);
            if let Some((name, x)) = named(&ind).into_iter().find(|(_, x)| !x.is_finite()) {
                return Err(ModelError::BadState(format!("the synchronous average in the state gives {name} = {x}")));
            }
        }
        self.sim.set_state(s.sim);
        self.sensor = s.sensor.clone();
        self.last = s.last;
        self.sa = s.sa.clone();
        self.indicators = s.indicators;
        Ok(())
    }
}

/// modelDescription.xml of GearDyn, as checked in under `modelDescription/`.
pub fn model_description() -> String {
    fmi_layer::fmi2::model_description::<GearDynFmu>()
}

/// modelDescription.xml of GearDyn3.fmu, FMI 3.0 (`modelDescription/fmi3/`).
pub fn model_description_fmi3() -> String {
    fmi_layer::fmi3::model_description::<GearDynFmu>()
}

/// The variable list as docs/variables.md holds it (generated; tests/fmu_table.rs keeps it true).
pub fn variables_markdown() -> String {
    fmi_layer::variables_markdown::<GearDynFmu>("cargo run --release -p fmu-build -- --write-model-description")
}

/// The FMU's documentation page (documentation/index.html).
pub fn documentation() -> String {
    let intro = "<p>Co-Simulation, FMI 2.0 (GearDyn.fmu) or FMI 3.0 (GearDyn3.fmu, the same binary, which adds \
                 <code>sa.waveform</code> and the 3-vectors). Defaults are set A of the paper (17/49 teeth, module 2.5 mm, DIN 10); \
                 set B (17/38, module 3 mm, DIN 7) ships as <code>GearDyn_setB.json</code> beside the FMU. \
                 All values in SI units; display units in brackets. Parameters are fixed: set them before \
                 the end of initialisation (fmi2ExitInitializationMode, fmi3ExitInitializationMode). Inputs are held \
                 constant over a communication step.</p>";
    fmi_layer::documentation::<GearDynFmu>(intro)
}
