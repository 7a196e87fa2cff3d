//! The variable dependencies of ModelStructure and the directional, adjoint
//! and output derivatives of FMI 3.0.

use super::*;

/// What `vr` depends on now: ModelStructure's entry (FMI 3.0 2.2.10).
fn dependencies_of<M: Model>(
    inst: &Instance<M>,
    vr: Fmi3ValueReference,
) -> Result<&[u32], CallError> {
    let initializing = matches!(inst.state, State::Instantiated | State::InitializationMode);
    inst.description()
        .dependencies(vr, initializing)
        .ok_or_else(|| {
            let name = inst
                .description()
                .variable(vr)
                .map_or_else(|| format!("value reference {vr}"), |v| v.name.clone());
            Refused(format!(
                "{name} is no unknown of ModelStructure {}",
                if initializing {
                    "in Initialization Mode (InitialUnknown)"
                } else {
                    "(Output, ContinuousStateDerivative or EventIndicator)"
                }
            ))
        })
}

/// # Safety
/// FMI 3.0 fmi3GetNumberOfVariableDependencies.
pub unsafe fn get_number_of_variable_dependencies<M: Model>(
    c: Fmi3Instance,
    vr: Fmi3ValueReference,
    n: *mut usize,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        if n.is_null() {
            return Err(Refused("nDependencies is NULL".into()));
        }
        let count = dependencies_of(inst, vr)?.len();
        // SAFETY: the importer's non-NULL variable (checked above).
        unsafe { *n = count };
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, Function::GetNumberOfVariableDependencies, body) }
}

/// # Safety
/// FMI 3.0 fmi3GetVariableDependencies: the dependencies of ModelStructure,
/// every one of kind fmi3Dependent, all scalars (element index 0).
pub unsafe fn get_variable_dependencies<M: Model>(
    c: Fmi3Instance,
    dependent: Fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut Fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut Fmi3DependencyKind,
    n_dependencies: usize,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        let deps = dependencies_of(inst, dependent)?;
        if deps.len() != n_dependencies {
            return Err(Refused(format!(
                "nDependencies = {n_dependencies}, but the variable has {} (fmi3GetNumberOfVariableDependencies)",
                deps.len()
            )));
        }
        let n = n_dependencies;
        // SAFETY: the importer passes arrays of nDependencies elements (FMI 3.0); `slice_mut` refuses NULL.
        let (dependent_elements, independent_vrs, independent_elements, kinds) = unsafe {
            (
                slice_mut(element_indices_of_dependent, n, "elementIndicesOfDependent")?,
                slice_mut(independents, n, "independents")?,
                slice_mut(
                    element_indices_of_independents,
                    n,
                    "elementIndicesOfIndependents",
                )?,
                slice_mut(dependency_kinds, n, "dependencyKinds")?,
            )
        };
        for (i, &d) in deps.iter().enumerate() {
            dependent_elements[i] = 0;
            independent_vrs[i] = d;
            independent_elements[i] = 0;
            kinds[i] = FMI3_DEPENDENT;
        }
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, Function::GetVariableDependencies, body) }
}

/// # Safety
/// FMI 3.0 fmi3GetDirectionalDerivative.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative3<M: Model>(
    c: Fmi3Instance,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const Fmi3Float64,
    n_seed: usize,
    sensitivity: *mut Fmi3Float64,
    n_sensitivity: usize,
) -> Fmi3Status {
    let function = Function::GetDirectionalDerivative;
    if n_seed != n_knowns || n_sensitivity != n_unknowns {
        let why = format!(
            "nSeed = {n_seed} must be nKnowns = {n_knowns} and nSensitivity = {n_sensitivity} nUnknowns = {n_unknowns} (no arrays)"
        );
        // SAFETY: the importer's instance, checked by `call`.
        return unsafe { refuse::<M>(c, function, why) };
    }
    // SAFETY: the importer's pointers go on unchanged; the FMI 2.0 function checks them.
    unsafe {
        get_directional_derivative::<M>(
            c,
            unknowns,
            n_unknowns,
            knowns,
            n_knowns,
            seed,
            sensitivity,
        )
    }
}

/// # Safety
/// FMI 3.0 fmi3GetAdjointDerivative: sensitivity = J^T seed, from the same
/// partial derivatives as the directional derivative.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_adjoint_derivative<M: Model>(
    c: Fmi3Instance,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const Fmi3Float64,
    n_seed: usize,
    sensitivity: *mut Fmi3Float64,
    n_sensitivity: usize,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        if n_seed != n_unknowns || n_sensitivity != n_knowns {
            return Err(Refused(format!(
                "nSeed = {n_seed} must be nUnknowns = {n_unknowns} and nSensitivity = {n_sensitivity} nKnowns = {n_knowns} (no arrays)"
            )));
        }
        // SAFETY: the importer passes arrays as long as the lengths it gives (FMI 3.0);
        // `slice` refuses NULL with a length.
        let (unknowns, knowns, seeds, out) = unsafe {
            (
                slice(unknowns, n_unknowns, "unknowns")?,
                slice(knowns, n_knowns, "knowns")?,
                slice(seed, n_seed, "seed")?,
                slice_mut(sensitivity, n_sensitivity, "sensitivity")?,
            )
        };
        jacobian_product(inst, unknowns, knowns, seeds, out, Product::Adjoint)
    };
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, Function::GetAdjointDerivative, body) }
}

/// # Safety
/// FMI 3.0 fmi3GetOutputDerivatives.
pub unsafe fn get_output_derivatives<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    order: *const Fmi3Int32,
    value: *mut Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    check_lengths!(M, c, Function::GetRealOutputDerivatives, n_values, nvr);
    // SAFETY: the importer's pointers go on unchanged; the FMI 2.0 function checks them.
    unsafe { get_real_output_derivatives::<M>(c, vr, nvr, order, value) }
}
