//! # hipawo — HiPAWO from Python
//!
//! The Python module `hipawo`: worlds built from occupancy maps or read from world files,
//! plans made with HiPAWO or its baselines (the GIL released while planning), plans
//! validated and repaired, rooms segmented. Thin: every call is the library crates'.
//!
//! ```python
//! import hipawo
//! world = hipawo.load_world("domains/worlds/figure6.ron")
//! plan = world.plan("Reported(cup)")
//! print(plan.status, len(plan.primitives))
//! print(world.validate(plan)["valid"])
//! ```

use hipawo_refine::plan_file::{Event, PlanFile};
use hipawo_refine::{Limits, PlannerKind, Worlds, parse_goal};
use jah_domain::{Hierarchy, WorldModel};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::Path;
use std::time::Duration;
use world_model::world::CheckedWorld;

/// The allocator of the `hipawo` command, so that plans take the time they take there.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[path = "../../hipawo-cli/src/shipped.rs"]
#[allow(dead_code)]
mod shipped;

create_exception!(
    hipawo,
    InputError,
    PyValueError,
    "A file or request that cannot be used: `file`, `line` and `column` say where (None where unknown)."
);

/// An `InputError` with where it is.
fn input_error(message: String, at: Option<(&Path, usize, usize)>) -> PyErr {
    let err = InputError::new_err(message);
    Python::attach(|py| {
        let value = err.value(py);
        let (file, line, column) = match at {
            Some((f, l, c)) => (
                Some(f.to_string_lossy().into_owned()),
                (l > 0).then_some(l),
                (c > 0).then_some(c),
            ),
            None => (None, None, None),
        };
        let _ = value.setattr("file", file);
        let _ = value.setattr("line", line);
        let _ = value.setattr("column", column);
    });
    err
}

fn file_error(e: file_error::FileError) -> PyErr {
    let message = e.to_string();
    input_error(message, Some((&e.file, e.line, e.column)))
}

fn request_error(e: impl std::fmt::Display) -> PyErr {
    input_error(e.to_string(), None)
}

/// A domain: a folder (or its `hierarchy.ron`), or a shipped domain's name.
fn domain(name: &str, levels: Option<usize>) -> PyResult<Hierarchy> {
    let path = Path::new(name);
    let h = if path.exists() {
        jah_domain::load_hierarchy(path).map_err(file_error)?
    } else if let Some(manifest) = shipped::domain(name) {
        jah_domain::hierarchy::load_hierarchy_with(&manifest, &shipped::read).map_err(file_error)?
    } else {
        return Err(input_error(
            format!(
                "{name}: no such domain folder (shipped domains: {})",
                shipped::DOMAINS.join(", ")
            ),
            None,
        ));
    };
    match levels {
        None => Ok(h),
        Some(n) => h
            .lowest(n)
            .ok_or_else(|| input_error(format!("levels={n}: the domain has fewer levels"), None)),
    }
}

fn planner(name: &str) -> PyResult<PlannerKind> {
    PlannerKind::from_name(name).ok_or_else(|| {
        input_error(
            format!("planner `{name}`: one of hipawo, hp, ca, flat"),
            None,
        )
    })
}

/// A Python object from JSON text (through the `json` module).
fn from_json(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// A world: its nodes, spaces, rooms, objects and the robot's start.
#[pyclass(module = "hipawo", frozen)]
struct World {
    world: CheckedWorld,
    /// Its model (levels, neighbours, distances), made once.
    model: WorldModel,
}

/// A plan, or the answer that there is none.
#[pyclass(module = "hipawo", frozen)]
struct Plan {
    file: PlanFile,
}

#[pymethods]
impl Plan {
    /// `"found"`, `"no_plan"` (proved) or `"budget_exhausted"`.
    #[getter]
    fn status(&self) -> &str {
        &self.file.status
    }

    /// The executable primitives, in order: `(action, [args])`, names as strings and
    /// integers as ints.
    #[getter]
    fn primitives(&self, py: Python<'_>) -> PyResult<Vec<(String, Py<PyAny>)>> {
        self.file
            .primitives
            .iter()
            .map(|a| {
                let args = serde_json::to_string(&a.args).expect("arguments serialize");
                Ok((a.action.clone(), from_json(py, &args)?))
            })
            .collect()
    }

    /// The plan tree as nested dicts `{"action", "level", "children", "subproblem"?}`, or
    /// None without a plan.
    #[getter]
    fn tree(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let text = serde_json::to_string(&self.file.tree).expect("a tree serializes");
        from_json(py, &text)
    }

    /// The statistics: `expansions`, `subproblems`, `facts`, `backtracks`, `wall_ms`.
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let text = serde_json::to_string(&self.file.stats).expect("statistics serialize");
        from_json(py, &text)
    }

    /// Why there is no plan, when there is none.
    #[getter]
    fn reason(&self) -> Option<&str> {
        self.file.reason.as_deref()
    }

    /// The plan file's JSON, as `hipawo plan --format json` writes it.
    fn to_json(&self) -> String {
        self.file.to_json()
    }

    /// A plan read from a plan file's JSON text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Plan> {
        let file = PlanFile::parse(text, Path::new("<plan>")).map_err(file_error)?;
        Ok(Plan { file })
    }

    fn __repr__(&self) -> String {
        format!(
            "<hipawo.Plan {} {} primitives for {}>",
            self.file.status,
            self.file.primitives.len(),
            self.file.goal
        )
    }
}

impl World {
    fn of(world: CheckedWorld) -> World {
        World {
            model: WorldModel::new(world.clone()),
            world,
        }
    }
}

#[pymethods]
impl World {
    /// Plans `goal` (`"Reported(cup)"`; several literals separated by commas) with a
    /// domain (a folder or a shipped domain's name) and a planner (`hipawo`, `hp`, `ca`,
    /// `flat`), from the world's start, within `timeout_ms` (0: no limit). The GIL is
    /// released while it plans.
    #[pyo3(signature = (goal, domain = "fetch-report", planner = "hipawo", timeout_ms = 10_000, levels = None))]
    fn plan(
        &self,
        py: Python<'_>,
        goal: &str,
        domain: &str,
        planner: &str,
        timeout_ms: u64,
        levels: Option<usize>,
    ) -> PyResult<Plan> {
        let h = self::domain(domain, levels)?;
        let kind = self::planner(planner)?;
        let model = &self.model;
        let goal = parse_goal(goal, model).map_err(request_error)?;
        let limits = Limits {
            timeout: (timeout_ms > 0).then(|| Duration::from_millis(timeout_ms)),
            ..Limits::default()
        };
        let report = py
            .detach(|| hipawo_refine::plan(&h, model, &goal, kind, &limits))
            .map_err(request_error)?;
        Ok(Plan {
            file: PlanFile::of_report(&report, domain),
        })
    }

    /// Checks `plan` on this world with its domain (`domain`, else the plan's own):
    /// `{"valid": bool, "message": str, "primitives": int, "distance": float}`.
    #[pyo3(signature = (plan, domain = None))]
    fn validate(&self, py: Python<'_>, plan: &Plan, domain: Option<&str>) -> PyResult<Py<PyAny>> {
        let name = domain
            .map(str::to_owned)
            .or_else(|| plan.file.domain.clone())
            .unwrap_or_else(|| shipped::DEFAULT_DOMAIN.to_owned());
        let h = self::domain(&name, None)?;
        let worlds = Worlds {
            first: &self.model,
            then: Vec::new(),
        };
        let result = if plan.file.status != "found" {
            serde_json::json!({"valid": false, "message": format!("no plan: {}", plan.file.status), "primitives": 0, "distance": 0.0})
        } else {
            match py.detach(|| hipawo_refine::validate(&h, &worlds, &plan.file)) {
                Err(e) => return Err(request_error(e)),
                Ok(Ok(v)) => {
                    serde_json::json!({"valid": true, "message": "valid", "primitives": v.primitives, "distance": v.distance})
                }
                Ok(Err(e)) => {
                    serde_json::json!({"valid": false, "message": e.to_string(), "primitives": plan.file.primitives.len(), "distance": 0.0})
                }
            }
        };
        from_json(py, &result.to_string())
    }

    /// Repairs `plan` after its first `done` primitives, when the change set `changes`
    /// (a dict or JSON text of `blocked_edges`, `reopened_edges`, `closed_nodes`,
    /// `moved_objects`) becomes true: the executed part kept, the sub-trees the change
    /// breaks refined again.
    #[pyo3(signature = (plan, done, changes, domain = None, timeout_ms = 10_000))]
    fn repair(
        &self,
        py: Python<'_>,
        plan: &Plan,
        done: usize,
        changes: &Bound<'_, PyAny>,
        domain: Option<&str>,
        timeout_ms: u64,
    ) -> PyResult<Plan> {
        let text: String = match changes.extract::<String>() {
            Ok(t) => t,
            Err(_) => py
                .import("json")?
                .call_method1("dumps", (changes,))?
                .extract()?,
        };
        let set = world_model::changes::parse_changes(
            &text,
            world_model::world::Format::Json,
            Path::new("<changes>"),
        )
        .map_err(file_error)?;
        let name = domain
            .map(str::to_owned)
            .or_else(|| plan.file.domain.clone())
            .unwrap_or_else(|| shipped::DEFAULT_DOMAIN.to_owned());
        let h = self::domain(&name, None)?;
        let changed = set
            .apply_to(&self.world, &text, Path::new("<changes>"))
            .map_err(file_error)?;
        let after = WorldModel::new(changed);
        let worlds = Worlds {
            first: &self.model,
            then: Vec::new(),
        };
        let limits = Limits {
            timeout: (timeout_ms > 0).then(|| Duration::from_millis(timeout_ms)),
            ..Limits::default()
        };
        let report = py
            .detach(|| hipawo_refine::repair(&h, (&worlds, &after), &plan.file, done, &limits))
            .map_err(request_error)?;
        let event = Event {
            after: done,
            changes: set,
        };
        Ok(Plan {
            file: PlanFile::of_repair(&plan.file, &report, event),
        })
    }

    /// The viewer's page of this world (and of `plan`, over the map `map_yaml` if given):
    /// one self-contained HTML file, as `hipawo view` writes it. Written to `out` if
    /// given; the page's text is returned either way.
    #[pyo3(signature = (plan = None, map_yaml = None, out = None))]
    fn view(&self, plan: Option<&Plan>, map_yaml: Option<&str>, out: Option<&str>) -> PyResult<String> {
        use world_abstraction::picture::map_image;
        let grid = map_yaml
            .map(|m| world_abstraction::occupancy::load_map(Path::new(m)))
            .transpose()
            .map_err(file_error)?;
        let map = grid.as_ref().map(map_image).map(|(png, origin, size)| {
            hipawo_refine::viewer::MapImage { png, origin, size }
        });
        let goto = jah_domain::Roles::default().goto;
        let html = hipawo_refine::viewer::view_html(
            &self.world,
            plan.map(|p| &p.file),
            map.as_ref(),
            &goto,
        )
        .map_err(request_error)?;
        if let Some(out) = out {
            file_error::writing::write_atomically(Path::new(out), html.as_bytes())
                .map_err(file_error)?;
        }
        Ok(html)
    }

    /// The world file's content as a dict (the fields of the RON form).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let text = serde_json::to_string(self.world.world()).expect("a world serializes");
        from_json(py, &text)
    }

    /// Writes the world file (`.ron`, `.json` or `.hwb`, by the extension).
    fn save(&self, path: &str) -> PyResult<()> {
        world_model::world::save_world(self.world.world(), Path::new(path)).map_err(file_error)
    }

    /// The number of L0 nodes.
    #[getter]
    fn node_count(&self) -> usize {
        self.world.world().nodes.len()
    }

    /// The rooms' names.
    #[getter]
    fn rooms(&self) -> Vec<String> {
        self.world.world().rooms.clone()
    }

    fn __repr__(&self) -> String {
        let w = self.world.world();
        format!(
            "<hipawo.World {} rooms, {} spaces, {} nodes>",
            w.rooms.len(),
            w.spaces.len(),
            w.nodes.len()
        )
    }
}

/// Reads a world file (`.ron`, `.json` or `.hwb`).
#[pyfunction]
fn load_world(path: &str) -> PyResult<World> {
    let world = world_model::world::load_world(Path::new(path)).map_err(file_error)?;
    Ok(World::of(world))
}

/// The map pipeline (GVD, nodes, spaces, rooms) on a ROS map_server map, with a
/// semantics file if given.
fn built(
    map_yaml: &str,
    semantics: Option<&str>,
    robot_radius: f64,
) -> PyResult<world_abstraction::build::BuiltWorld> {
    use world_abstraction::{build, gvd::GvdParams, segmentation::SegmentationParams};
    let grid = world_abstraction::occupancy::load_map(Path::new(map_yaml))
        .map_err(|e| input_error(e.to_string(), Some((Path::new(map_yaml), 0, 0))))?;
    let semantics = semantics
        .map(|s| world_abstraction::semantics::load_semantics(Path::new(s)).map_err(file_error))
        .transpose()?;
    let params = GvdParams {
        robot_radius,
        ..GvdParams::default()
    };
    build::build_world(
        &grid,
        &params,
        &SegmentationParams::default(),
        semantics.as_ref(),
    )
    .map_err(|e| {
        input_error(
            format!("{map_yaml}: {e}"),
            Some((Path::new(map_yaml), 0, 0)),
        )
    })
}

/// Builds a world from a ROS map_server map (its YAML), with a semantics file (named
/// regions, objects, the robot's start) if given.
#[pyfunction]
#[pyo3(signature = (map_yaml, semantics = None, robot_radius = 0.2))]
fn build_world(map_yaml: &str, semantics: Option<&str>, robot_radius: f64) -> PyResult<World> {
    let b = built(map_yaml, semantics, robot_radius)?;
    let world = world_model::world::check_world(b.world, map_yaml).map_err(file_error)?;
    Ok(World::of(world))
}

/// The room segmentation of a map: a numpy array of the map's shape (row 0 the image's
/// top row) holding each cell's segment (0 where not free), and the segments,
/// `[{"id", "room", "cells", "area_m2"}]` — `room` the world's room whose nodes lie in the
/// segment (None for a segment no node of the graph reaches).
#[pyfunction]
#[pyo3(signature = (map_yaml, robot_radius = 0.2))]
fn segment_rooms(
    py: Python<'_>,
    map_yaml: &str,
    robot_radius: f64,
) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
    let grid = world_abstraction::occupancy::load_map(Path::new(map_yaml))
        .map_err(|e| input_error(e.to_string(), Some((Path::new(map_yaml), 0, 0))))?;
    let b = built(map_yaml, None, robot_radius)?;
    let labels = &b.rooms;
    let (w, h) = (labels.width(), labels.height());
    let mut bytes = Vec::with_capacity(w * h * 4);
    let mut cells = vec![0usize; labels.count() as usize + 1];
    for y in (0..h).rev() {
        for x in 0..w {
            let l = labels.get(x, y);
            bytes.extend_from_slice(&l.to_le_bytes());
            if let Some(n) = cells.get_mut(l as usize) {
                *n += 1;
            }
        }
    }
    // The room of each segment: that of the nodes inside it.
    let mut room_of = vec![None; cells.len()];
    for n in &b.world.nodes {
        let (cx, cy) = grid.world_to_cell(n.x, n.y);
        let (cx, cy) = (cx.round(), cy.round());
        if cx < 0.0 || cy < 0.0 || cx as usize >= w || cy as usize >= h {
            continue;
        }
        let l = labels.get(cx as usize, cy as usize) as usize;
        let room = b
            .world
            .spaces
            .iter()
            .find(|s| s.name == n.space)
            .map(|s| s.room.clone());
        if let Some(slot) = room_of.get_mut(l).filter(|_| l > 0) {
            slot.get_or_insert_with(|| room.unwrap_or_default());
        }
    }
    let numpy = py.import("numpy")?;
    let array = numpy
        .call_method1("frombuffer", (pyo3::types::PyBytes::new(py, &bytes), "<u4"))?
        .call_method1("reshape", ((h, w),))?
        .call_method0("copy")?;
    let cell_area = grid.resolution * grid.resolution;
    let segments: Vec<serde_json::Value> = (1..cells.len())
        .map(|l| {
            serde_json::json!({"id": l, "room": room_of[l], "cells": cells[l], "area_m2": cells[l] as f64 * cell_area})
        })
        .collect();
    Ok((
        array.unbind(),
        from_json(py, &serde_json::Value::from(segments).to_string())?,
    ))
}

#[pymodule]
fn hipawo(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<World>()?;
    m.add_class::<Plan>()?;
    m.add_function(wrap_pyfunction!(load_world, m)?)?;
    m.add_function(wrap_pyfunction!(build_world, m)?)?;
    m.add_function(wrap_pyfunction!(segment_rooms, m)?)?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("DOMAINS", shipped::DOMAINS.to_vec())?;
    Ok(())
}
