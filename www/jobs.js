// The one queue of worker tasks (pool.task: 'optimize', 'placement', 'compare') for the
// comparison panels and the sweep: at most app.workers run at once over all of them, so that
// together they never ask more of the workers than there are. The next task to start is the
// oldest of the lane (a panel, the sweep) that runs the fewest, so a panel's task does not
// wait for a whole sweep. Waiting tasks count in #status's data-tasks (onCount).

import { cancelledError } from './pool.js';

export function createJobs(app, onCount = () => {}) {
  const waiting = [];
  const running = new Map(); // lane -> tasks running
  const load = (lane) => running.get(lane) ?? 0;
  let total = 0; // tasks running

  function pump() {
    while (total < app.workers && waiting.length) {
      const t = waiting.reduce((a, b) => (load(b.lane) < load(a.lane) ? b : a));
      waiting.splice(waiting.indexOf(t), 1);
      total += 1;
      running.set(t.lane, load(t.lane) + 1);
      t.task = app.pool.task(t.request, t.progress);
      t.started = true;
      t.task.promise.then(t.resolve, t.reject).finally(() => {
        total -= 1;
        running.set(t.lane, load(t.lane) - 1);
        pump();
      });
    }
    onCount(waiting.length);
  }

  /**
   * Queues a task; returns {promise, cancel, started} as pool.task does (a waiting task's
   * cancel rejects it at once, `cancelled` set), `started` once it runs on a worker.
   */
  function submit(lane, request, progress) {
    const t = { lane, request, progress, started: false, task: null };
    t.promise = new Promise((resolve, reject) => Object.assign(t, { resolve, reject }));
    t.cancel = () => {
      if (t.task) t.task.cancel();
      else if (waiting.includes(t)) {
        waiting.splice(waiting.indexOf(t), 1); // frees no worker: nothing else starts
        onCount(waiting.length);
        t.reject(cancelledError());
      }
    };
    waiting.push(t);
    pump();
    return t;
  }

  /**
   * One job at a time in `lane` (a panel's work for one input). `run(key, work)` starts
   * `work(job)` unless work for `key` is running or finished, cancelling any other; `stop()`
   * cancels unfinished work (the next `run` with its key redoes it) and says whether there was
   * any. `job.task(request, progress)` is a queued task's promise, cancelled with the job;
   * after each await, `job.live()` says whether the job still counts. `onError(e)`: it failed.
   */
  function single(lane, onError) {
    let job = null;
    const stop = () => {
      if (!job || job.finished || job.stopped) return false;
      job.stopped = true;
      for (const t of job.tasks) t.cancel();
      return true;
    };
    const run = (key, work) => {
      if (job && job.key === key && !job.stopped) return;
      stop();
      const j = { key, stopped: false, finished: false, tasks: new Set() };
      j.live = () => job === j && !j.stopped;
      j.task = (request, progress) => {
        const t = submit(lane, request, progress);
        j.tasks.add(t);
        return t.promise.finally(() => j.tasks.delete(t));
      };
      job = j;
      const ended = (e) => {
        if (!j.live() || e?.cancelled) return;
        j.finished = true;
        if (e) onError(e);
      };
      work(j).then(() => ended(), ended);
    };
    return { run, stop };
  }

  return { submit, single, waiting: () => waiting.length };
}
