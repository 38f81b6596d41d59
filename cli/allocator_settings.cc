// jemalloc's settings for kenning-full, read by jemalloc itself when it starts
// (the `malloc_conf` symbol; MALLOC_CONF in the environment still overrides
// them). Freed pages are kept for 60 s instead of jemalloc's default (10 s
// dirty, then returned at once): every forward pass of the embedder allocates
// and frees the same large buffers, and returning them made each pass fault
// them in again. On 2 cores, 4 connections posting JPEGs: 82 against 70
// images/s, 24 against 28 ms of CPU a request, the same peak RSS (276 MB);
// docs/benchmarks.md, "The JPEG path". Without jemalloc (the sanitizer
// builds) nothing reads it.
extern "C" {
const char* malloc_conf = "dirty_decay_ms:60000,muzzy_decay_ms:60000";
}
