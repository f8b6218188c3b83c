/* Evaluation probe for issue 12 (not part of the crate): PCG with a PETSc
 * preconditioner (-pc_type gamg | hypre) on a stiffness exported by
 * `cargo bench --bench export_stiffness -- N OUT`.
 *
 * Usage: petsc_eval OUT [PETSc options], e.g.
 *   petsc_eval /tmp/k1e4 -pc_type gamg
 *   petsc_eval /tmp/k1e4 -pc_type hypre -pc_hypre_type boomeramg
 * Sequential AIJ matrix with block size 3, near-null space = the six rigid-body
 * modes from the node coordinates (MatNullSpaceCreateRigidBody; used by GAMG,
 * ignored by hypre), CG with the unpreconditioned residual norm, stopping at
 * ||b - Ax|| / ||b|| <= 1e-10. Prints setup s, solve s, iterations and the
 * true final relative residual.
 * Build (Debian petsc-dev 3.18):
 *   PKG_CONFIG_PATH=/usr/lib/petscdir/petsc3.18/x86_64-linux-gnu-real/lib/pkgconfig \
 *   mpicc -O2 petsc_eval.c $(pkg-config --cflags --libs PETSc) */
#include <petscksp.h>

int main(int argc, char **argv) {
  char path[4096], line[512];
  PetscFunctionBeginUser;
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCheck(argc >= 2, PETSC_COMM_SELF, PETSC_ERR_USER, "usage: petsc_eval OUT [options]");
  const char *pre = argv[1];
  /* Matrix: count entries per row of the full (mirrored) matrix first. */
  snprintf(path, sizeof path, "%s.mtx", pre);
  FILE *f = fopen(path, "r");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open %s", path);
  do { PetscCheck(fgets(line, sizeof line, f), PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "eof"); } while (line[0] == '%');
  long n, m, nz;
  sscanf(line, "%ld %ld %ld", &n, &m, &nz);
  PetscInt *ri = malloc(nz * sizeof *ri), *ci = malloc(nz * sizeof *ci), *cnt = calloc(n, sizeof *cnt);
  PetscScalar *v = malloc(nz * sizeof *v);
  for (long k = 0; k < nz; k++) {
    long r, c; double x;
    PetscCheck(fscanf(f, "%ld %ld %lf", &r, &c, &x) == 3, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "bad entry");
    ri[k] = r - 1; ci[k] = c - 1; v[k] = x;
    cnt[r - 1]++; if (r != c) cnt[c - 1]++;
  }
  fclose(f);
  Mat A;
  PetscCall(MatCreate(PETSC_COMM_SELF, &A));
  PetscCall(MatSetSizes(A, n, n, n, n));
  PetscCall(MatSetType(A, MATSEQAIJ));
  PetscCall(MatSetBlockSize(A, 3));
  PetscCall(MatSeqAIJSetPreallocation(A, 0, cnt));
  for (long k = 0; k < nz; k++) {
    PetscCall(MatSetValue(A, ri[k], ci[k], v[k], ADD_VALUES));
    if (ri[k] != ci[k]) PetscCall(MatSetValue(A, ci[k], ri[k], v[k], ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatSetOption(A, MAT_SPD, PETSC_TRUE));
  free(ri); free(ci); free(v); free(cnt);
  /* Right-hand side. */
  Vec b, x, coords, r;
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, n, &b));
  snprintf(path, sizeof path, "%s.rhs", pre);
  f = fopen(path, "r");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open %s", path);
  PetscCheck(fgets(line, sizeof line, f) && fgets(line, sizeof line, f), PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "header");
  PetscScalar *a;
  PetscCall(VecGetArray(b, &a));
  for (long k = 0; k < n; k++) PetscCheck(fscanf(f, "%lf", &a[k]) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "rhs");
  PetscCall(VecRestoreArray(b, &a));
  fclose(f);
  /* Coordinates (block size 3) and the rigid-body near-null space. */
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, n, &coords));
  PetscCall(VecSetBlockSize(coords, 3));
  snprintf(path, sizeof path, "%s.xyz", pre);
  f = fopen(path, "r");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open %s", path);
  PetscCall(VecGetArray(coords, &a));
  for (long k = 0; k < n; k++) PetscCheck(fscanf(f, "%lf", &a[k]) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "xyz");
  PetscCall(VecRestoreArray(coords, &a));
  fclose(f);
  MatNullSpace nsp;
  PetscCall(MatNullSpaceCreateRigidBody(coords, &nsp));
  PetscCall(MatSetNearNullSpace(A, nsp));
  /* Solver. */
  KSP ksp; PC pc;
  PetscCall(KSPCreate(PETSC_COMM_SELF, &ksp));
  PetscCall(KSPSetOperators(ksp, A, A));
  PetscCall(KSPSetType(ksp, KSPCG));
  PetscCall(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
  PetscCall(KSPSetTolerances(ksp, 1e-10, 0.0, PETSC_DEFAULT, 1000));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(KSPSetFromOptions(ksp));
  PetscCall(VecDuplicate(b, &x));
  PetscCall(VecDuplicate(b, &r));
  PetscLogDouble t0, t1, t2;
  PetscCall(PetscTime(&t0));
  PetscCall(KSPSetUp(ksp));
  PetscCall(PCSetUp(pc));
  PetscCall(PetscTime(&t1));
  PetscCall(KSPSolve(ksp, b, x));
  PetscCall(PetscTime(&t2));
  PetscInt its; KSPConvergedReason why; PCType pct;
  PetscCall(KSPGetIterationNumber(ksp, &its));
  PetscCall(KSPGetConvergedReason(ksp, &why));
  PetscCall(PCGetType(pc, &pct));
  PetscReal nb, nr;
  PetscCall(MatMult(A, x, r));
  PetscCall(VecAYPX(r, -1.0, b));
  PetscCall(VecNorm(r, NORM_2, &nr));
  PetscCall(VecNorm(b, NORM_2, &nb));
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
    "petsc %s: unknowns %ld, nnz(lower) %ld, setup %.2f s, solve %.2f s, iterations %d, relative residual %.2e, reason %s\n",
    pct, n, nz, t1 - t0, t2 - t1, (int)its, (double)(nr / nb), KSPConvergedReasons[why]));
  /* Write the solution for comparison with other solvers. */
  snprintf(path, sizeof path, "%s.%s.x", pre, pct);
  f = fopen(path, "w");
  const PetscScalar *xa;
  PetscCall(VecGetArrayRead(x, &xa));
  for (long k = 0; k < n; k++) fprintf(f, "%.17e\n", xa[k]);
  PetscCall(VecRestoreArrayRead(x, &xa));
  fclose(f);
  PetscCall(MatNullSpaceDestroy(&nsp));
  PetscCall(KSPDestroy(&ksp));
  PetscCall(MatDestroy(&A));
  PetscCall(VecDestroy(&b)); PetscCall(VecDestroy(&x)); PetscCall(VecDestroy(&r)); PetscCall(VecDestroy(&coords));
  PetscCall(PetscFinalize());
  return 0;
}
