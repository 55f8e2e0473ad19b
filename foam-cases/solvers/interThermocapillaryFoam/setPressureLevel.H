// interThermocapillaryFoam: in a closed box (p_rgh needs a reference) shift p to pRefValue in
// pRefCell and recompute p_rgh = p - rho gh (createFields.H at the start, pEqn.H after each
// pressure solution).
if (p_rgh.needReference())
{
    p += dimensionedScalar
    (
        "p",
        p.dimensions(),
        pRefValue - getRefCellValue(p, pRefCell)
    );
    p_rgh = p - rho*gh;
}
