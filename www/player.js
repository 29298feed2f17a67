// The time player: Play/Pause runs through the horizon, the slider scrubs; model.time is the
// index into the shown result's field_times. Sets app.player {toggle, step, scrub}.

import { $, sig } from './format.js';

const PLAY_SECONDS = 6; // the whole horizon plays in this long
// With prefers-reduced-motion the horizon plays in this many jumps instead of an animation.
const REDUCED_STEPS = 10;
const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)');

export function setupPlayer(app) {
  const { model } = app;
  const play = $('play');
  const time = $('time');
  const timeValue = $('time-value');
  let playing = false;
  let lastFrame = 0;
  let position = 0; // fractional index while playing
  let frames = 0;
  let timer = 0; // the next jump, under reduced motion

  function showTime() {
    const t = model.result?.sim.field_times[model.time] ?? 0;
    timeValue.textContent = `t = ${sig(t, 3)}`;
    time.setAttribute('aria-valuetext', `t = ${sig(t, 3)}`);
  }

  function setTime(k) {
    const K = model.result?.scenario.intervals ?? 0;
    const next = Math.max(0, Math.min(K, Math.round(k)));
    if (next === model.time) return;
    model.time = next;
    time.value = String(next);
    showTime();
    app.redraw('map', 'profile', 'norms');
  }

  function setPlaying(on) {
    clearTimeout(timer);
    playing = on && Boolean(model.result);
    play.textContent = playing ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(playing));
    if (playing) {
      if (model.time >= model.result.scenario.intervals) setTime(0);
      position = model.time;
      lastFrame = performance.now();
      if (reducedMotion.matches) timer = setTimeout(jump, (PLAY_SECONDS * 1000) / REDUCED_STEPS);
      else requestAnimationFrame(tick);
    }
  }

  // Reduced motion: a tenth of the horizon at a time, a still picture in between.
  function jump() {
    if (!playing || !model.result) return;
    play.dataset.frames = String(++frames);
    const K = model.result.scenario.intervals;
    position = Math.min(K, position + K / REDUCED_STEPS);
    setTime(position);
    if (position >= K) setPlaying(false);
    else timer = setTimeout(jump, (PLAY_SECONDS * 1000) / REDUCED_STEPS);
  }

  function tick(now) {
    if (!playing || !model.result) return;
    play.dataset.frames = String(++frames); // so a stopped player can be told from a slow one
    const K = model.result.scenario.intervals;
    position += ((now - lastFrame) / 1000 / PLAY_SECONDS) * K;
    lastFrame = now;
    setTime(Math.min(K, position));
    if (position >= K) setPlaying(false);
    else requestAnimationFrame(tick);
  }

  const step = (dk) => {
    setPlaying(false);
    setTime(model.time + dk);
  };
  const toggle = () => setPlaying(!playing);

  app.on('result', (r) => {
    const K = r.scenario.intervals;
    model.time = Math.min(model.time, K);
    time.max = String(K);
    time.value = String(model.time);
    time.disabled = false;
    play.disabled = false;
    showTime();
  });
  play.addEventListener('click', toggle);
  time.addEventListener('input', () => {
    setPlaying(false);
    setTime(Number(time.value));
  });

  app.player = {
    toggle,
    step,
    scrub(t) {
      const r = model.result;
      if (!r) return;
      setPlaying(false);
      setTime((t / r.scenario.horizon) * r.scenario.intervals);
    },
  };
}
