//! # hipawo-refine — the HiPAWO procedure and its baselines
//!
//! Will hold (issue "JAH hierarchical domains … `hipawo plan`"): StateAbstractionChains,
//! GenerateHighestAbsPlan and ActionRefinement down to L0 (each abstract step refined by
//! decomposing the same-named compound action one level down with `aec-planner`), the
//! dummy actions GotoGoalSpace / GotoGoalNode, the plan tree; and the paper's baselines
//! in the same code: `hp` (world abstraction, fresh search per refinement), `ca`
//! (compound actions on the whole L0 world) and `flat` (the planner on L0 primitives).
//!
//! Nothing is implemented here yet.

#![forbid(unsafe_code)]
