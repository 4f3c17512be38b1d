// Builds the viewer as ONE self-contained script (IIFE, three.js and the CSS inlined) that
// robopack's C++ report writer inlines into the HTML page. CMake sets ROBOPACK_VIEWER_OUT to
// the build folder; by hand (`npm run build`) it goes to dist/.
import { defineConfig } from 'vite';
import { fileURLToPath } from 'node:url';

export default defineConfig({
  logLevel: 'warn',
  build: {
    outDir: process.env.ROBOPACK_VIEWER_OUT || 'dist',
    emptyOutDir: true,
    target: 'es2020',
    minify: true,
    sourcemap: false,
    reportCompressedSize: false,
    cssCodeSplit: false,
    // Keep the bundled libraries' license headers (three.js: MIT, whose notice must stay with
    // every copy; the report pages inline this script).
    rolldownOptions: { output: { comments: { legal: true } } },
    lib: {
      entry: fileURLToPath(new URL('./src/main.js', import.meta.url)),
      formats: ['iife'],
      name: 'RobopackViewer',
      fileName: () => 'viewer.js',
    },
  },
});
