// The saved page's loader, a classic script the server inlines into page.html: ES modules
// cannot be imported from file:// paths, so each inlined module becomes a blob: URL, its
// relative import specifiers rewritten to the blob: URLs of the modules they name (a page from
// file:// may import the blob: URLs it made; e2e.save_page checks it in Chromium, offline), and
// the entry module's start() gets the page's data. Not a module itself: it runs as it is.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('litstream-page').textContent);
  var urls = {};

  // "js/render/glb.js" for "./glb.js" imported by "js/render/browser-renderer.js".
  function resolve(from, specifier) {
    var parts = from.split('/').slice(0, -1);
    specifier.split('/').forEach(function (part) {
      if (part === '..') parts.pop();
      else if (part !== '.') parts.push(part);
    });
    return parts.join('/');
  }

  function moduleUrl(path, chain) {
    if (urls[path]) return urls[path];
    if (typeof data.modules[path] !== 'string') throw new Error('module ' + path + ' is not in this page');
    if (chain.indexOf(path) >= 0) throw new Error('modules import each other: ' + chain.concat(path).join(' -> '));
    var source = data.modules[path].replace(/(\bfrom\s*|\bimport\s*)(['"])(\.{1,2}\/[^'"]+)\2/g, function (all, keyword, quote, specifier) {
      return keyword + quote + moduleUrl(resolve(path, specifier), chain.concat(path)) + quote;
    });
    urls[path] = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
    return urls[path];
  }

  function fail(err) {
    var status = document.getElementById('status');
    status.textContent = 'This page could not start / このページを開始できません: ' + String(err && err.message || err);
    status.hidden = false;
    document.body.dataset.state = 'failed';
  }

  try {
    import(moduleUrl(data.entry, [])).then(function (entry) { return entry.start(data); }).catch(fail);
  } catch (err) {
    fail(err);
  }
})();
