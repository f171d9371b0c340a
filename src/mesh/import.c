/* Surface import through assimp: the only file of footfe that includes assimp. Every mesh of the
 * scene is merged with its node transform, polygons are triangulated by assimp, and vertices are
 * welded here by position (assimp's JoinIdenticalVertices keys on all vertex attributes and
 * leaves STL facets unshared). See footfe/mesh.h.
 *
 * assimp is loaded on first use (dlopen of the library the build found, FF_ASSIMP_SONAME) rather
 * than linked: loading and relocating it and the C++ runtime it pulls in costs every footfe
 * process about 9 ms (measured on the 2-core VM: 21.4 ms for an empty program linked with
 * footfe's libraries, 12.3 ms without assimp), a tenth of a small solve, which never imports a
 * surface. */
#include "footfe/mesh.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef FF_ASSIMP_SONAME
#error "FF_ASSIMP_SONAME (the assimp library's soname) is set by CMakeLists.txt"
#endif

static struct {
  pthread_once_t once;
  const struct aiScene *(*import_file)(const char *, unsigned int);
  void (*release_import)(const struct aiScene *);
  const char *(*get_error_string)(void);
  char error[256];
} assimp = {.once = PTHREAD_ONCE_INIT};

static void assimp_load(void) {
  void *lib = dlopen(FF_ASSIMP_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (lib) {
    /* POSIX's sanctioned way from a dlsym void * to a function pointer. */
    *(void **)&assimp.import_file = dlsym(lib, "aiImportFile");
    *(void **)&assimp.release_import = dlsym(lib, "aiReleaseImport");
    *(void **)&assimp.get_error_string = dlsym(lib, "aiGetErrorString");
    if (assimp.import_file && assimp.release_import && assimp.get_error_string) return;
  }
  const char *why = dlerror();
  snprintf(assimp.error, sizeof(assimp.error), "%s", why ? why : "a function is missing");
  assimp.import_file = NULL;
}

/* 4x4 affine product c = a * b for assimp's row-major matrices. */
static struct aiMatrix4x4 mat_mul(const struct aiMatrix4x4 *a, const struct aiMatrix4x4 *b) {
  const float *pa = &a->a1, *pb = &b->a1;
  struct aiMatrix4x4 c;
  float *pc = &c.a1;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      float s = 0.0f;
      for (int k = 0; k < 4; k++) s += pa[4 * i + k] * pb[4 * k + j];
      pc[4 * i + j] = s;
    }
  return c;
}

/* Count (pass 0) or copy (pass 1) the triangles of node and its children. */
static void collect(const struct aiScene *sc, const struct aiNode *node, struct aiMatrix4x4 parent, int pass,
                    ff_surface *s, int *nv, int *nt) {
  struct aiMatrix4x4 g = mat_mul(&parent, &node->mTransformation);
  for (unsigned m = 0; m < node->mNumMeshes; m++) {
    const struct aiMesh *mesh = sc->mMeshes[node->mMeshes[m]];
    int base = *nv;
    if (pass == 1)
      for (unsigned v = 0; v < mesh->mNumVertices; v++) {
        const struct aiVector3D p = mesh->mVertices[v];
        s->x[3 * (base + v) + 0] = (double)g.a1 * p.x + (double)g.a2 * p.y + (double)g.a3 * p.z + g.a4;
        s->x[3 * (base + v) + 1] = (double)g.b1 * p.x + (double)g.b2 * p.y + (double)g.b3 * p.z + g.b4;
        s->x[3 * (base + v) + 2] = (double)g.c1 * p.x + (double)g.c2 * p.y + (double)g.c3 * p.z + g.c4;
      }
    *nv += (int)mesh->mNumVertices;
    for (unsigned f = 0; f < mesh->mNumFaces; f++) {
      const struct aiFace *face = &mesh->mFaces[f];
      if (face->mNumIndices != 3) continue; /* points and lines */
      if (pass == 1)
        for (int k = 0; k < 3; k++) s->tri[3 * *nt + k] = base + (int)face->mIndices[k];
      (*nt)++;
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; c++) collect(sc, node->mChildren[c], g, pass, s, nv, nt);
}

int ff_surface_import(const char *path, double scale, const double *transform, ff_surface *out, ff_ctx *ctx) {
  int err = FF_OK;
  const struct aiScene *sc = NULL;
  ff_surface s;
  ff_surface_init(&s);
  ff_surface_init(out);
  FF_CHECK(ctx, path != NULL, FF_ERR_INPUT, "surface import: no file name given");
  FF_CHECK(ctx, scale > 0.0, FF_ERR_INPUT, "%s: scale must be positive (got %g)", path, scale);
  pthread_once(&assimp.once, assimp_load);
  FF_CHECK(ctx, assimp.import_file != NULL, FF_ERR_IO,
           "%s: cannot load the assimp library %s (%s); install it (Debian: libassimp5)", path, FF_ASSIMP_SONAME,
           assimp.error);
  sc = assimp.import_file(path, aiProcess_Triangulate);
  FF_CHECK(ctx, sc != NULL, FF_ERR_INPUT, "%s: cannot read surface: %s", path, assimp.get_error_string());
  FF_CHECK(ctx, sc->mRootNode != NULL && sc->mNumMeshes > 0, FF_ERR_INPUT, "%s: no mesh in the file", path);
  struct aiMatrix4x4 id;
  memset(&id, 0, sizeof(id));
  id.a1 = id.b2 = id.c3 = id.d4 = 1.0f;
  int nv = 0, nt = 0;
  collect(sc, sc->mRootNode, id, 0, &s, &nv, &nt);
  FF_CHECK(ctx, nt > 0, FF_ERR_INPUT, "%s: the file has no triangles (only points or lines)", path);
  FF_CALLOC(ctx, s.x, 3 * (size_t)nv);
  FF_CALLOC(ctx, s.tri, 3 * (size_t)nt);
  s.nvert = nv;
  s.ntri = nt;
  nv = nt = 0;
  collect(sc, sc->mRootNode, id, 1, &s, &nv, &nt);
  FF_TRY(ff_strdup(path, &s.name, ctx));
  FF_TRY(ff_surface_weld(&s, FF_WELD_REL_TOL, NULL, ctx));
  ff_surface_transform(&s, scale, transform);
  *out = s;
  ff_surface_init(&s);
cleanup:
  if (sc) assimp.release_import(sc);
  ff_surface_free(&s);
  return err;
}
