// Three pages, one bundle: the designer (/), the study admin (/admin) and a participant's study
// (/study/<token>). `ird studio` serves web/dist; nothing is fetched from a CDN.
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

export default defineConfig({
  base: '/',
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    // three.js is one ~550 kB chunk, fetched only by the arm view (grid pages never load it).
    chunkSizeWarningLimit: 700,
    rollupOptions: {
      input: {
        designer: resolve(import.meta.dirname, 'index.html'),
        admin: resolve(import.meta.dirname, 'admin.html'),
        study: resolve(import.meta.dirname, 'study.html'),
      },
    },
  },
});
