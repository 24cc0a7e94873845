#!/usr/bin/env bash
# Pressure drop of a packed bed by CFD (OpenFOAM, serial), against the Ergun and
# Eisfeld-Schnitzlein correlations. See docs/cfd.md and the usage text below.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
PY=/usr/bin/python3

usage() {
  cat <<'EOF'
Usage: tools/cfd/run-case.sh FLUID.stl --diameter D --z0 Z0 --z1 Z1 --dp DP --eps EPS [options]

Meshes the fluid region of a packed bed (an ASCII multi-solid STL in mm with the
solids inlet, outlet, wall and pellets, as written by
`vdbpack export BED_DIR -o FILE.stl --what fluid --contacts bridges`), solves
steady laminar flow through it with simpleFoam (one process), measures the pressure
drop per length between two planes inside the bed and compares it with the Ergun
(150, 1.75) and Eisfeld-Schnitzlein (2001) correlations.

Required (lengths in mm, the STL's unit):
  --diameter D        column inner diameter
  --z0 Z0 --z1 Z1     inlet and outlet planes (z0 may lie below the bed: an empty entry)
  --dp DP             pellet diameter (spheres), or d_pv, the equal-volume sphere
                      diameter, for other shapes (see --cylinder)
  --eps EPS           bed voidage (e.g. bulk_voidage of the bed's summary.json)

Options:
  --eps-from FILE     read --eps from a summary.json (key bulk_voidage)
  --shape S           sphere (default), cylinder or other: which Eisfeld-Schnitzlein
                      constants (other: their all-shapes set)
  --cylinder D,H      solid cylinders D x H mm: sets --shape cylinder and --dp d_pv
  --re RE             particle Reynolds number rho U d_p / mu (default 5)
  --fluid F           water (default) or air, at 20 degC
  --cells-per-dp N    finest cells across one d_p (default 24; 16 is 2.5x faster and 7 % lower on dp/L, docs/cfd.md)
  --level L           refinement levels at the surfaces over the background mesh (default 2)
  --planes ZA ZB      measurement planes, mm (default: 1 d_p inside the pellets' z extent)
  --max-iter N        most simpleFoam iterations (default 3000)
  --name NAME         case name (default: the STL's base name)
  --work DIR          work folder (default build/cfd/NAME)
  --keep-mesh         reuse the mesh of an earlier run in DIR (skip meshing; give the
                      same geometry and mesh options as that run)
  --no-install        do not install OpenFOAM when it is missing; fail instead
  -h, --help          this text

OpenFOAM: uses Debian's `openfoam` package (Debian 12: OpenFOAM v1912, binaries in
/usr/bin, project files in /usr/share/openfoam); installs it with apt-get when no
OpenFOAM is found and this runs as root. Another installation is used when its
etc/bashrc is already sourced, or FOAM_BASHRC points to it.

Writes DIR/case (the OpenFOAM case and its logs), DIR/plan.json, DIR/timings.tsv,
DIR/results.json and DIR/results.md, and prints the figures.
EOF
}

msg() { printf '[run-case] %s\n' "$*"; }
die() { printf '[run-case] error: %s\n' "$*" >&2; exit 1; }

# ------------------------------------------------------------------ arguments
STL="" D="" Z0="" Z1="" DP="" EPS="" EPS_SRC="" SHAPE=sphere RE=5 FLUID=water
CPD=24 LEVEL=2 PLANES="" MAXIT=3000 NAME="" WORK="" KEEP_MESH=0 INSTALL=1 CYL=""
need() { [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value (see -h)"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --diameter) need "$@"; D="$2"; shift 2 ;;
    --z0) need "$@"; Z0="$2"; shift 2 ;;
    --z1) need "$@"; Z1="$2"; shift 2 ;;
    --dp) need "$@"; DP="$2"; shift 2 ;;
    --eps) need "$@"; EPS="$2"; shift 2 ;;
    --eps-from) need "$@"; EPS_SRC="$2"; shift 2 ;;
    --shape) need "$@"; SHAPE="$2"; shift 2 ;;
    --cylinder) need "$@"; CYL="$2"; shift 2 ;;
    --re) need "$@"; RE="$2"; shift 2 ;;
    --fluid) need "$@"; FLUID="$2"; shift 2 ;;
    --cells-per-dp) need "$@"; CPD="$2"; shift 2 ;;
    --level) need "$@"; LEVEL="$2"; shift 2 ;;
    --planes) [[ $# -ge 3 ]] || die "--planes needs two values"; PLANES="$2 $3"; shift 3 ;;
    --max-iter) need "$@"; MAXIT="$2"; shift 2 ;;
    --name) need "$@"; NAME="$2"; shift 2 ;;
    --work) need "$@"; WORK="$2"; shift 2 ;;
    --keep-mesh) KEEP_MESH=1; shift ;;
    --no-install) INSTALL=0; shift ;;
    -*) die "unknown option $1 (see -h)" ;;
    *) [[ -z "$STL" ]] || die "more than one STL given ($STL, $1)"; STL="$1"; shift ;;
  esac
done
[[ -n "$STL" ]] || { usage >&2; die "no fluid STL given"; }
[[ -f "$STL" ]] || die "no such file: $STL"
if [[ -n "$CYL" ]]; then
  SHAPE=cylinder
  DP="$($PY -c "import sys; sys.path.insert(0,'$HERE'); import ergun; d,h=map(float,'$CYL'.split(',')); print(f'{ergun.d_pv_cylinder(d,h):.6g}')")" \
    || die "--cylinder wants D,H in mm, e.g. --cylinder 6,6"
  msg "cylinders $CYL mm: d_pv = $DP mm"
fi
if [[ -n "$EPS_SRC" ]]; then
  [[ -f "$EPS_SRC" ]] || die "no such file: $EPS_SRC"
  EPS="$($PY -c "import json,sys; print(json.load(open(sys.argv[1]))['bulk_voidage'])" "$EPS_SRC")" \
    || die "$EPS_SRC has no key bulk_voidage"
  msg "bed voidage $EPS (bulk_voidage of $EPS_SRC)"
fi
[[ -n "$D" ]] || die "missing --diameter (see -h)"
[[ -n "$Z0" ]] || die "missing --z0 (see -h)"
[[ -n "$Z1" ]] || die "missing --z1 (see -h)"
[[ -n "$DP" ]] || die "missing --dp (or --cylinder) (see -h)"
[[ -n "$EPS" ]] || die "missing --eps (or --eps-from) (see -h)"
case "$SHAPE" in sphere|cylinder|other) ;; *) die "--shape must be sphere, cylinder or other" ;; esac
case "$FLUID" in water|air) ;; *) die "--fluid must be water or air" ;; esac
[[ -n "$NAME" ]] || NAME="$(basename "${STL%.*}")"
[[ -n "$WORK" ]] || WORK="$ROOT/build/cfd/$NAME"
STL="$(cd "$(dirname "$STL")" && pwd)/$(basename "$STL")"
CASE="$WORK/case"

# ------------------------------------------------------------------ OpenFOAM
foam_works() { (cd /tmp && simpleFoam -help >/dev/null 2>&1); }

find_bashrc() {
  local c
  for c in "${FOAM_BASHRC:-}" \
           /usr/share/openfoam/etc/bashrc \
           /usr/lib/openfoam/openfoam*/etc/bashrc \
           /opt/openfoam*/etc/bashrc /opt/OpenFOAM-*/etc/bashrc \
           "$HOME"/OpenFOAM/OpenFOAM-*/etc/bashrc; do
    [[ -n "$c" && -f "$c" ]] && { echo "$c"; return 0; }
  done
  return 1
}

source_openfoam() {
  local rc
  if command -v simpleFoam >/dev/null 2>&1 && foam_works; then
    return 0
  fi
  rc="$(find_bashrc)" || return 1
  msg "sourcing OpenFOAM environment $rc"
  # The bashrc reads unset variables and, in Debian's package, calls helper scripts
  # that the package does not ship (bin/foamEtcFile): it prints errors and still
  # sets WM_PROJECT_DIR, which is all the /usr/bin binaries need.
  set +eu
  # shellcheck disable=SC1090
  source "$rc" >"${TMPDIR:-/tmp}/run-case-bashrc.$$.log" 2>&1
  set -eu
  export WM_PROJECT_DIR="${WM_PROJECT_DIR:-$(cd "$(dirname "$rc")/.." && pwd)}"
  if [[ ! -d "$WM_PROJECT_DIR/etc" ]]; then
    WM_PROJECT_DIR="$(cd "$(dirname "$rc")/.." && pwd)"
    export WM_PROJECT_DIR
  fi
  [[ -n "${FOAM_APPBIN:-}" && -d "${FOAM_APPBIN}" ]] && export PATH="$FOAM_APPBIN:$PATH"
  command -v simpleFoam >/dev/null 2>&1 && foam_works
}

if ! source_openfoam; then
  [[ $INSTALL -eq 1 ]] || die "OpenFOAM not found (and --no-install given): apt-get install openfoam"
  [[ $(id -u) -eq 0 ]] || die "OpenFOAM not found; install it as root: apt-get update && apt-get install -y openfoam"
  msg "OpenFOAM not found: installing Debian's openfoam package (apt-get update; apt-get install -y openfoam)"
  apt-get update >/dev/null || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get install -y openfoam >/dev/null || die "apt-get install openfoam failed"
  source_openfoam || die "openfoam installed, but simpleFoam does not run (see ${TMPDIR:-/tmp}/run-case-bashrc.$$.log)"
fi
for t in blockMesh surfaceFeatureExtract snappyHexMesh checkMesh simpleFoam postProcess surfaceTransformPoints; do
  command -v "$t" >/dev/null 2>&1 || die "OpenFOAM tool $t not on PATH"
done
FOAM_VER="$(cd /tmp && simpleFoam -help 2>&1 | sed -n 's/^Using: *//p' | head -1)"
msg "OpenFOAM: $(command -v simpleFoam) (${FOAM_VER:-unknown version}), WM_PROJECT_DIR=${WM_PROJECT_DIR:-unset}"

# ------------------------------------------------------------------ plan
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
CASE="$WORK/case"
msg "work folder $WORK"
[[ $KEEP_MESH -eq 1 && -f "$CASE/constant/polyMesh/faces" ]] || KEEP_MESH=0
plan_args=(--work "$WORK" --stl "$STL" --diameter "$D" --z0 "$Z0" --z1 "$Z1" --dp "$DP" --eps "$EPS"
           --eps-source "$EPS_SRC" --shape "$SHAPE" --re "$RE" --fluid "$FLUID"
           --cells-per-dp "$CPD" --level "$LEVEL" --max-iter "$MAXIT")
# shellcheck disable=SC2206
[[ -z "$PLANES" ]] || plan_args+=(--planes $PLANES)
PLAN="$($PY "$HERE/case.py" plan "${plan_args[@]}")" || die "planning failed (see above)"
eval "$PLAN"
[[ "$P_CLOSED" == yes ]] || msg "warning: with coincident vertices merged (as STL readers do), $P_OPEN_EDGES edges are not shared by exactly two triangles and $P_DEGENERATE triangles have zero area; snappyHexMesh copes with a few, but it may leak"
[[ -z "$P_EXTRA" ]] || msg "warning: solids other than inlet/outlet/wall/pellets are meshed as walls: $P_EXTRA"
msg "plan: background cell ${P_D0} m, ${P_NXY}x${P_NXY}x${P_NZ} blocks, levels $LEVEL, U = $P_U m/s, Q = $P_Q m3/s, planes z = $P_ZA, $P_ZB m"

TIMINGS="$WORK/timings.tsv"
if [[ $KEEP_MESH -eq 1 ]]; then
  msg "reusing the mesh in $CASE (--keep-mesh)"
  : >"$TIMINGS.tmp"
  if [[ -f "$TIMINGS" ]]; then
    grep -E '^(surfaceTransformPoints|blockMesh|surfaceFeatureExtract|snappyHexMesh|checkMesh)\b' "$TIMINGS" >"$TIMINGS.tmp" || true
  fi
  mv "$TIMINGS.tmp" "$TIMINGS"
  rm -rf "$CASE"/[1-9]* "$CASE/postProcessing" "$CASE/0"
else
  rm -rf "$CASE"
  : >"$TIMINGS"
fi
mkdir -p "$CASE/system" "$CASE/constant/triSurface" "$CASE/0.orig"

# run_stage NAME CMD...: runs CMD in the case, logs to case/log.NAME, records its wall time
run_stage() {
  local name="$1"; shift
  local t0 t1 dt
  msg "$name ..."
  t0=$(date +%s.%N)
  if ! (cd "$CASE" && "$@") >"$CASE/log.$name" 2>&1; then
    tail -n 30 "$CASE/log.$name" >&2
    die "$name failed; log: $CASE/log.$name"
  fi
  t1=$(date +%s.%N)
  dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  printf '%s\t%s\n' "$name" "$dt" >>"$TIMINGS"
  msg "$name done in $dt s"
}

header() {
  cat <<EOF
FoamFile
{
    version     2.0;
    format      ascii;
    class       $1;
    object      $2;
}
EOF
}

# ------------------------------------------------------------------ dictionaries
write_mesh_dicts() {
  header dictionary blockMeshDict >"$CASE/system/blockMeshDict"
  cat >>"$CASE/system/blockMeshDict" <<EOF
// background mesh: a box around the column, cubic cells of ${P_D0} m
convertToMeters 1;
vertices
(
    ($P_XMIN $P_XMIN $P_ZMIN) ($P_XMAX $P_XMIN $P_ZMIN) ($P_XMAX $P_XMAX $P_ZMIN) ($P_XMIN $P_XMAX $P_ZMIN)
    ($P_XMIN $P_XMIN $P_ZMAX) ($P_XMAX $P_XMIN $P_ZMAX) ($P_XMAX $P_XMAX $P_ZMAX) ($P_XMIN $P_XMAX $P_ZMAX)
);
blocks ( hex (0 1 2 3 4 5 6 7) ($P_NXY $P_NXY $P_NZ) simpleGrading (1 1 1) );
edges ();
boundary ( box { type patch; faces ( (0 3 2 1) (4 5 6 7) (0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5) ); } );
mergePatchPairs ();
EOF

  header dictionary surfaceFeatureExtractDict >"$CASE/system/surfaceFeatureExtractDict"
  cat >>"$CASE/system/surfaceFeatureExtractDict" <<EOF
// sharp edges (the inlet and outlet rims, bridge ends) and the edges between solids
fluid.stl
{
    extractionMethod    extractFromSurface;
    includedAngle       120;
    geometricTestOnly   no;
    writeObj            no;
}
EOF

  local lio=$(( LEVEL > 0 ? LEVEL - 1 : 0 ))
  local PELLETS_REGION="" PELLETS_LEVEL=""
  if [[ "$P_HAS_PELLETS" == yes ]]; then
    PELLETS_REGION="            pellets { name pellets; }"
    PELLETS_LEVEL="                pellets { level ($LEVEL $LEVEL); patchInfo { type wall; } }"
  fi
  header dictionary snappyHexMeshDict >"$CASE/system/snappyHexMeshDict"
  cat >>"$CASE/system/snappyHexMeshDict" <<EOF
castellatedMesh true;
snap            true;
addLayers       false;

geometry
{
    fluid.stl
    {
        type triSurfaceMesh;
        name fluid;
        regions
        {
            inlet   { name inlet; }
            outlet  { name outlet; }
            wall    { name wall; }
$PELLETS_REGION
        }
    }
}

castellatedMeshControls
{
    maxLocalCells       3000000;
    maxGlobalCells      20000000;
    minRefinementCells  10;
    maxLoadUnbalance    0.10;
    nCellsBetweenLevels 3;
    features ( { file "fluid.eMesh"; level 0; } );
    refinementSurfaces
    {
        fluid
        {
            level ($LEVEL $LEVEL);
            patchInfo { type wall; }
            regions
            {
                inlet   { level ($lio $lio); patchInfo { type patch; } }
                outlet  { level ($lio $lio); patchInfo { type patch; } }
                wall    { level ($LEVEL $LEVEL); patchInfo { type wall; } }
$PELLETS_LEVEL
            }
        }
    }
    resolveFeatureAngle 30;
    refinementRegions {}
    locationInMesh $P_INSIDE;
    allowFreeStandingZoneFaces true;
}

snapControls
{
    nSmoothPatch    3;
    tolerance       2.0;
    nSolveIter      50;
    nRelaxIter      5;
    nFeatureSnapIter 10;
    implicitFeatureSnap    false;
    explicitFeatureSnap    true;
    multiRegionFeatureSnap true;
}

addLayersControls
{
    relativeSizes true;
    layers {}
    expansionRatio 1.2;
    finalLayerThickness 0.5;
    minThickness 0.1;
    nGrow 0;
    featureAngle 60;
    nRelaxIter 3;
    nSmoothSurfaceNormals 1;
    nSmoothNormals 3;
    nSmoothThickness 10;
    maxFaceThicknessRatio 0.5;
    maxThicknessToMedialRatio 0.3;
    minMedialAxisAngle 90;
    nBufferCellsNoExtrude 0;
    nLayerIter 50;
}

meshQualityControls
{
    maxNonOrtho 65;
    maxBoundarySkewness 20;
    maxInternalSkewness 4;
    maxConcave 80;
    minVol 1e-18;
    minTetQuality 1e-15;
    minArea -1;
    minTwist 0.02;
    minDeterminant 0.001;
    minFaceWeight 0.05;
    minVolRatio 0.01;
    minTriangleTwist -1;
    nSmoothScale 4;
    errorReduction 0.75;
    relaxed { maxNonOrtho 75; }
}

mergeTolerance 1e-6;
EOF
}

write_solver_dicts() {
  header dictionary controlDict >"$CASE/system/controlDict"
  cat >>"$CASE/system/controlDict" <<EOF
application     simpleFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         $MAXIT;
deltaT          1;
writeControl    timeStep;
writeInterval   $MAXIT;
purgeWrite      0;
writeFormat     ascii;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   6;
runTimeModifiable false;

// pressure (kinematic, p/rho) averaged over two cutting planes inside the bed and
// over the inlet and outlet; flow rates through them, to check continuity
planeA { type cuttingPlane; planeType pointAndNormal; pointAndNormalDict { point (0 0 $P_ZA); normal (0 0 1); } interpolate false; }
planeB { type cuttingPlane; planeType pointAndNormal; pointAndNormalDict { point (0 0 $P_ZB); normal (0 0 1); } interpolate false; }
sfv { type surfaceFieldValue; libs ("libfieldFunctionObjects.so"); writeControl timeStep; writeInterval 1; writeFields false; log false; }

functions
{
    pPlaneA  { \$sfv; regionType sampledSurface; name planeA; sampledSurfaceDict { \$planeA; } operation areaAverage; fields (p); }
    pPlaneB  { \$sfv; regionType sampledSurface; name planeB; sampledSurfaceDict { \$planeB; } operation areaAverage; fields (p); }
    qPlaneA  { \$sfv; regionType sampledSurface; name planeA; sampledSurfaceDict { \$planeA; } operation areaIntegrate; fields (U); }
    qPlaneB  { \$sfv; regionType sampledSurface; name planeB; sampledSurfaceDict { \$planeB; } operation areaIntegrate; fields (U); }
    pInlet   { \$sfv; regionType patch; name inlet;  operation areaAverage; fields (p); }
    pOutlet  { \$sfv; regionType patch; name outlet; operation areaAverage; fields (p); }
    qInlet   { \$sfv; regionType patch; name inlet;  operation sum; fields (phi); }
    qOutlet  { \$sfv; regionType patch; name outlet; operation sum; fields (phi); }
    residuals { type solverInfo; libs ("libutilityFunctionObjects.so"); fields (U p); writeControl timeStep; writeInterval 1; }
}
EOF

  header dictionary fvSchemes >"$CASE/system/fvSchemes"
  cat >>"$CASE/system/fvSchemes" <<'EOF'
ddtSchemes      { default steadyState; }
gradSchemes     { default Gauss linear; grad(U) cellLimited Gauss linear 1; }
divSchemes
{
    default         none;
    div(phi,U)      bounded Gauss linearUpwind grad(U);
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear limited corrected 0.5; }
interpolationSchemes { default linear; }
snGradSchemes   { default limited corrected 0.5; }
EOF

  header dictionary fvSolution >"$CASE/system/fvSolution"
  cat >>"$CASE/system/fvSolution" <<'EOF'
solvers
{
    p  { solver GAMG; smoother GaussSeidel; tolerance 1e-10; relTol 0.05; }
    U  { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-12; relTol 0.1; }
}
SIMPLE
{
    consistent      yes;
    nNonOrthogonalCorrectors 1;
    residualControl { p 1e-5; U 1e-6; }
}
relaxationFactors
{
    fields    { p 1; }
    equations { U 0.9; }
}
EOF

  header dictionary transportProperties >"$CASE/constant/transportProperties"
  cat >>"$CASE/constant/transportProperties" <<EOF
transportModel  Newtonian;
nu              $P_NU;   // $FLUID at 20 degC, m2/s
EOF
  header dictionary turbulenceProperties >"$CASE/constant/turbulenceProperties"
  echo "simulationType laminar;" >>"$CASE/constant/turbulenceProperties"

  header volVectorField U >"$CASE/0.orig/U"
  cat >>"$CASE/0.orig/U" <<EOF
dimensions      [0 1 -1 0 0 0 0];
internalField   uniform (0 0 $P_U);
boundaryField
{
    ".*"    { type noSlip; }
    inlet   { type flowRateInletVelocity; volumetricFlowRate constant $P_Q; extrapolateProfile no; value uniform (0 0 $P_U); }
    outlet  { type inletOutlet; inletValue uniform (0 0 0); value uniform (0 0 $P_U); }
}
EOF
  header volScalarField p >"$CASE/0.orig/p"
  cat >>"$CASE/0.orig/p" <<'EOF'
dimensions      [0 2 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{
    ".*"    { type zeroGradient; }
    outlet  { type fixedValue; value uniform 0; }
}
EOF
}

# ------------------------------------------------------------------ run
write_solver_dicts
if [[ $KEEP_MESH -eq 0 ]]; then
  write_mesh_dicts
  run_stage surfaceTransformPoints surfaceTransformPoints -scale 0.001 "$STL" constant/triSurface/fluid.stl
  run_stage blockMesh blockMesh
  run_stage surfaceFeatureExtract surfaceFeatureExtract
  run_stage snappyHexMesh snappyHexMesh -overwrite
  run_stage checkMesh checkMesh
fi
grep -Eq '^\s*(inlet|outlet|wall|pellets)\s*$' "$CASE/constant/polyMesh/boundary" || die "the mesh has none of the patches inlet/outlet/wall/pellets"
PATCHES="inlet outlet wall"
[[ "$P_HAS_PELLETS" == yes ]] && PATCHES="$PATCHES pellets"
for p in $PATCHES; do
  nf="$(awk -v p="$p" '$1==p {f=1} f && $1=="nFaces" {gsub(";","",$2); print $2; exit}' "$CASE/constant/polyMesh/boundary")"
  [[ -n "$nf" && "$nf" -gt 0 ]] || die "patch $p has no faces in the mesh (see $CASE/log.snappyHexMesh)"
done
CELLS="$(sed -n 's/^ *cells: *\([0-9]*\).*/\1/p' "$CASE/log.checkMesh" | head -1)"
msg "mesh: $CELLS cells ($(grep -E 'Mesh OK|Failed [0-9]+ mesh checks' "$CASE/log.checkMesh" | head -1 | sed 's/^ *//'))"
rm -rf "$CASE/0" && cp -r "$CASE/0.orig" "$CASE/0"
run_stage simpleFoam simpleFoam
run_stage postProcess postProcess -funcs "(writeCellVolumes writeCellCentres)" -latestTime
LATEST="$(cd "$CASE" && foamListTimes -latestTime 2>/dev/null | tail -1)"
$PY "$HERE/fluidstl.py" meshslab "$CASE" "$LATEST" "$P_ZA" "$P_ZB" >"$WORK/meshslab.json" \
  || msg "warning: could not measure the mesh slab voidage"
msg "report"
$PY "$HERE/case.py" report --work "$WORK"
msg "results: $WORK/results.md and $WORK/results.json"
